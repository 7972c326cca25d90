"""Placement judged by physics: does an object let go here come to rest on or in its location?

A place or a serving is feasible where the released object (a food's slices: the pile they make)
comes to rest supported by the location, not on its rim, not off its edge, within the settle time
of world/settle.py, and leaves what already stands there where it was. The outline rule of
motion/room.py proposes and orders the poses; this decides. The cause of a refusal is a
`FailureKind` of its own (`PLACEMENT_KINDS`), so that the feedback and the reviser react to the
physical cause by symbol: the object slides off the location, rests on its rim, falls out of it,
does not come to rest, or there is no room (it, or what was there, ends on the table).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.scene.types import Location
from vilain_tamp.world.settle import Body, Rest, settle
from vilain_tamp.world.state import WorldState

__all__ = ["NUDGE", "RIM_BAND", "Verdict", "body_of", "judge_release", "judge_resting"]

#: a container's wall touched within this of its top (m) carries the object on its rim
RIM_BAND = 0.006
#: a release that comes to rest on other objects only (not on the location) is let go again this
#: far (m) aside, along x and along y: where it then ends elsewhere it only balanced there (an
#: apple let go exactly over a tomato's top stays on it in simulation, and on no real plate)
NUDGE = 0.003
#: ... and it ends "elsewhere" when its resting place moves by more than this beyond the nudge (m)
BALANCE_SHIFT = 0.005
CONTAINERS = ("bowl", "tray")


@dataclass(frozen=True)
class Verdict:
    """What physics says of one release: `cause` None when it rests there (then `pose` is where)."""

    cause: FailureKind | None
    comment: str
    pose: np.ndarray
    seconds: float

    @property
    def stable(self) -> bool:
        return self.cause is None


def body_of(world: MotionWorld, name: str, pose: np.ndarray) -> Body:
    """The body physics simulates for the movable object `name` at `pose` (slices: the food's pile)."""
    obj = world.model.objects[name]
    if obj.kind == "slices" and obj.source:
        return Body(name, world.scene.item(obj.source), np.asarray(pose, dtype=float), slices=True)
    return Body(name, world.scene.item(name), np.asarray(pose, dtype=float))


def judge_release(world: MotionWorld, state: WorldState, obj: str, location: str, pose: np.ndarray) -> Verdict:
    """Let `obj` go at `pose` (world) on `location`, with what stands there in `state` around it."""
    others = [name for name in state.objects_on(location) if name != obj and state.is_present(name)]
    bodies = [body_of(world, obj, pose)] + [body_of(world, n, state.object_pose(n)) for n in others]
    loc = world.scene.location(location)
    labels = [b.label() for b in bodies]
    rest = settle(loc, bodies)
    verdict = _verdict(loc, labels, rest, many=bodies[0].slices)
    if verdict.stable and not rest.touches[0] & {"support", "wall"}:
        return _unless_balanced(loc, bodies, labels, rest, verdict)
    return verdict


def _unless_balanced(loc: Location, bodies: Sequence[Body], labels: Sequence[str], rest: Rest, verdict: Verdict) -> Verdict:
    """`verdict`, unless the released body, resting on other objects only, ends elsewhere when let
    go NUDGE aside: then it only balances there, and does not come to rest (NOT_AT_REST)."""
    released, lies_on = bodies[0], [labels[j] for j in range(1, len(bodies)) if rest.names[j] in rest.touches[0]]
    for dx, dy in ((NUDGE, 0.0), (0.0, NUDGE)):
        moved = np.array(released.pose, dtype=float)
        moved[:2, 3] += (dx, dy)
        nudged = settle(loc, [replace(released, pose=moved), *bodies[1:]])
        shift = float(np.linalg.norm(nudged.poses[0][:2, 3] - rest.poses[0][:2, 3]))
        after = _verdict(loc, labels, nudged, many=released.slices)
        if after.stable and shift <= NUDGE + BALANCE_SHIFT:
            continue
        outcome = after.comment if not after.stable else f"it ends {shift * 100:.0f} cm away"
        thing = "they only balance" if released.slices else "it only balances"
        return Verdict(FailureKind.NOT_AT_REST, f"the {labels[0]} {'do' if released.slices else 'does'} not come to rest "
                       f"on the {', the '.join(lies_on) or 'objects there'}: {thing} there (let go {NUDGE * 1000:.0f} mm "
                       f"aside, {outcome})", verdict.pose, verdict.seconds + nudged.seconds)
    return verdict


def judge_resting(world: MotionWorld, state: WorldState, location: str) -> Verdict | None:
    """Whether what stands on `location` in `state` stays there (the end-state check); None when
    nothing does. The verdict is that of the first object that does not rest there, if one does not."""
    try:
        loc = world.scene.location(location)
    except KeyError:  # a fixture: nothing is judged there
        return None
    names = [name for name in state.objects_on(location) if state.is_present(name) and state.attached_to(name) is None]
    if not names or loc.kind == "holder":  # a knife stands in its holder's slot at the pose it was taken from
        return None
    bodies = [body_of(world, n, state.object_pose(n)) for n in names]
    rest = settle(loc, bodies)
    for k in range(len(names)):
        order = [k] + [j for j in range(len(names)) if j != k]
        seen = replace(rest, names=tuple(rest.names[j] for j in order), poses=tuple(rest.poses[j] for j in order),
                       touches=tuple(rest.touches[j] for j in order),
                       rim_contact=tuple(rest.rim_contact[j] for j in order))
        verdict = _verdict(loc, [bodies[j].label() for j in order], seen, alone=False, many=bodies[k].slices)
        if not verdict.stable:
            return verdict
    return Verdict(None, f"everything on the {location} rests there", rest.poses[0], rest.seconds)


def _verdict(loc: Location, labels: Sequence[str], rest: Rest, alone: bool = True, many: bool = False) -> Verdict:
    """The cause (None: it rests there) from how the simulation ended; `labels` name the bodies as
    the problem does, the released one first (`alone` False: all were there before, none released;
    `many`: the first is a pile of slices, said in the plural)."""
    touches, pose = rest.touches[0], rest.poses[0]
    thing, others = f"the {labels[0]}", list(labels[1:])

    def verb(one: str, more: str) -> str:
        return more if many else one

    into = "in" if loc.kind in CONTAINERS else "on"
    pushed = [labels[j] for j in range(1, len(labels)) if "ground" in rest.touches[j]]
    if alone and others and (pushed or "ground" in touches):
        what_falls = f"the {pushed[0]} is pushed off onto the table" if pushed else f"{thing} {verb('falls', 'fall')} onto the table"
        return Verdict(FailureKind.NO_ROOM, f"no room {into} the {loc.name} beside the {', the '.join(others)}: {what_falls}",
                       pose, rest.seconds)
    if "ground" in touches:
        if loc.kind in CONTAINERS:
            return Verdict(FailureKind.FALLS_OUT, f"{thing} {verb('falls', 'fall')} out of the {loc.name}", pose, rest.seconds)
        return Verdict(FailureKind.SLIDES_OFF, f"{thing} {verb('slides', 'slide')} off the {loc.name}", pose, rest.seconds)
    rim = rest.rim_contact[0]
    if rim is not None and rim >= loc.top_z - RIM_BAND:
        return Verdict(FailureKind.RESTS_ON_RIM, f"{thing} {verb('rests', 'rest')} on the rim of the {loc.name}", pose, rest.seconds)
    if not rest.at_rest or not _carried(rest)[0]:
        return Verdict(FailureKind.NOT_AT_REST, f"{thing} {verb('does', 'do')} not come to rest {into} the {loc.name} "
                       f"within {rest.seconds:.1f} s", pose, rest.seconds)
    return Verdict(None, f"{thing} {verb('comes', 'come')} to rest {into} the {loc.name}", pose, rest.seconds)


def _carried(rest: Rest) -> list[bool]:
    """For each body: does the location carry it, directly or through the bodies it lies on?"""
    carried = [bool(t & {"support", "wall"}) for t in rest.touches]
    changed = True
    while changed:
        changed = False
        for k, touches in enumerate(rest.touches):
            if not carried[k] and any(carried[j] and rest.names[j] in touches for j in range(len(carried)) if j != k):
                carried[k] = changed = True
    return carried
