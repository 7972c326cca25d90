"""Shortcuts of the backtracking search over a plan's actions: what makes a situation recognisable,
which failures no earlier choice can change (`hopeless`), and which earlier action a failure
depends on (`culprit`, for backjumps). Each is a plain function the action containers consult.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from vilain_tamp.contract.failures import PLACEMENT_KINDS, Failure, FailureKind, Phase
from vilain_tamp.contract.skills import Role
from vilain_tamp.motion.containers import Culprit, Hopeless, StepRef
from vilain_tamp.motion.core import InterfaceState
from vilain_tamp.motion.skills import known_skill
from vilain_tamp.world.state import WorldState


def state_signature(state: InterfaceState) -> int:
    """A hashable summary of the planning scene (rounded), to recognise a situation seen before."""
    ws = state.world
    parts: list[object] = []
    for robot in sorted(ws.joints):
        parts.append(np.round(ws.joints[robot], 5).tobytes())
        parts.append(round(ws.grippers[robot], 4))
    for name in sorted(ws.poses):
        parts.append((name, np.round(ws.poses[name], 5).tobytes(), ws.supports.get(name)))
    for name in sorted(ws.attachments):
        a = ws.attachments[name]
        parts.append((name, a.robot, np.round(a.tcp_T_object, 5).tobytes()))
    parts.append(tuple(sorted(tuple(sorted(p)) for p in ws.allowed)))
    return hash(tuple(parts))


def unreachable_where_it_stood(start: WorldState, obj: str) -> Hopeless:
    """`hopeless` test: only IK-reachability failures, and the object still stands where it began.

    An empty IK answer depends on the target pose alone, and the target follows from the
    object's pose; if no earlier action moved the object, no earlier choice can change it.
    """
    def hopeless(state: InterfaceState, failures: Sequence[Failure]) -> bool:
        if any(f.kind is not FailureKind.NO_IK for f in failures):
            return False
        ws = state.world
        if not ws.is_present(obj) or ws.attached_to(obj) or not start.is_present(obj) or start.attached_to(obj):
            return False
        return bool(np.allclose(ws.object_pose(obj), start.object_pose(obj), atol=1e-6))
    return hopeless


def grasp_culprit(steps: list[StepRef], position: int) -> Culprit:
    """`culprit` test: an IK-only failure on a held object depends only on how it was grasped.

    Returns the index of the action that grasped the object (a skill that declares `grasps`),
    so the search jumps straight back to it instead of trying every choice of the actions in
    between. A cut is asked about the hold instead (`hold_culprit`).
    """
    if _role(steps[position]) is Role.CUT:
        return hold_culprit(steps, position)
    obj = steps[position].args[1] if len(steps[position].args) > 1 else None
    grabbers = [i for i in range(position) if _grasped(steps[i]) == obj and obj is not None]

    def culprit(state: InterfaceState, failures: Sequence[Failure]) -> int | None:
        if obj is None or not grabbers or any(f.kind is not FailureKind.NO_IK for f in failures):
            return None
        if state.world.attached_to(obj) is None:
            return None
        target = grabbers[-1]
        return target if target < position - 1 else None  # the previous action backtracks anyway

    return culprit


def _grasped(step: StepRef) -> str | None:
    """The object a step takes into the hand, as its skill declares (`SkillSpec.grasps`)."""
    spec = known_skill(step.action)
    if spec is None or spec.grasps is None or len(step.args) <= spec.grasps:
        return None
    return step.args[spec.grasps]


def _role(step: StepRef) -> Role | None:
    spec = known_skill(step.action)
    return spec.role if spec is not None else None


def hold_culprit(steps: list[StepRef], position: int) -> Culprit:
    """`culprit` test of a slice: a cut that collides with the arm holding the food down, in every
    pose tried, is the fixture's doing.

    Where the cut goes follows the hold (the blade goes through the half away from the holding
    TCP, motion/pose_sources.py), and where the holding arm stands follows from the fixture
    alone; the tool grasp in between changes how the slicing hand holds the handle, not where
    the blade goes. So when every failure of the slice names a body of the holding arm, the
    next hold is the likelier fix: the search jumps back to the fixture instead of spending the
    slice's fresh attempts (an action makes at most 40, motion/containers.py) on every tool grasp
    of the first hold, after which later holds may never be tried. The tool grasps left
    untried for that hold are the price of this order; it is a heuristic, unlike the exact
    IK-only backjump of `grasp_culprit`.
    """
    step = steps[position]
    spec = known_skill(step.action)
    cut = spec.cuts[1] if spec is not None and spec.cuts else 2
    food = step.args[cut] if len(step.args) > cut else None
    holds = [i for i in range(position) if _role(steps[i]) is Role.HOLD and steps[i].args[1:2] == (food,)]

    def culprit(state: InterfaceState, failures: Sequence[Failure]) -> int | None:
        if food is None or not holds or not failures:
            return None
        holder = state.world.fixtured_by(food) if state.world.is_present(food) else None
        if holder is None or holder != steps[holds[-1]].args[0]:
            return None
        prefix = holder.lower() + "_"
        if not all(f.collisions and any(body.lower().startswith(prefix) for pair in f.collisions for body in pair)
                   for f in failures):
            return None
        target = holds[-1]
        return target if target < position - 1 else None  # the previous action backtracks anyway

    return culprit


#: failure kinds no earlier motion choice can change: what stands where and who holds what
#: follow from the symbolic steps alone, and whether an object comes to rest in its target from
#: its shape and the target's (physics judged the outline rule's spots before any motion; where
#: an earlier serving lies could matter for `no_room`, but the spots it was tried at were judged)
UNFIXABLE_KINDS = frozenset({FailureKind.STATE_MISMATCH}) | PLACEMENT_KINDS


def unfixable_or(other: Hopeless | None) -> Hopeless:
    """`hopeless` test: a step that contradicts the world, or an object that fits the target in
    no orientation, cannot be fixed by backtracking; otherwise ask `other`."""
    def hopeless(state: InterfaceState, failures: Sequence[Failure]) -> bool:
        if any(f.kind in UNFIXABLE_KINDS for f in failures):
            return True
        return bool(other is not None and other(state, failures))
    return hopeless


def destination_unreachable() -> Hopeless:
    """`hopeless` test for actions that grasp and place in one go (serve_food).

    If only the placing phase failed, and only for lack of IK, the destination is out of reach
    for every grasp this action itself chose; nothing an earlier action does changes that.
    """
    def hopeless(state: InterfaceState, failures: Sequence[Failure]) -> bool:
        placing = [f for f in failures if f.phase is Phase.PLACE]
        later = [f for f in failures if f.phase in _AFTER_PLACE]
        return bool(placing) and all(f.kind is FailureKind.NO_IK for f in placing) and not later

    return hopeless


#: the phases that follow the choice of a place pose (motion/action_phases.py `place_phase`)
_AFTER_PLACE = frozenset({Phase.LOWER, Phase.RELEASE, Phase.RETREAT, Phase.HOME})
