"""Re-validating a finished solution: replay every segment from the start state, densely.

Stages check their motions while searching; this is the independent second look a solution gets
before it is called verified. From the start state it replays the recorded scene events itself
(grasps, releases, holds, slices appearing: world/events.py), takes each motion's recorded
waypoints, and checks:
- continuity: a motion starts where its arm is in the replayed state;
- contacts: every contact a stage allowed is of an admissible kind (an object with the support
  surface it stands on, with a gripper's links, a tool with the food it cuts), never a wall,
  rim or arm link;
- placements: an object let go on a location comes to rest there in physics (motion/placement.py,
  the judgement the place poses were chosen by);
- collisions: every configuration along every motion, stepped so that no point of the arm,
  its fingers or its load moves more than `max_travel` between two checks, and every state a
  scene change produces.
A violation here means a stage let something through: the plan is reported as a failure with
kind `validation`, never as a success.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence, TypeVar

import numpy as np

from vilain_tamp.contract.failures import Failure, FailureKind, collision_comment, wall_hit
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.core import Segment
from vilain_tamp.motion.placement import judge_release
from vilain_tamp.motion.planners import Resolution, first_blocked, first_invalid
from vilain_tamp.motion.skills import known_skill
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.events import SceneEvent, apply_events
from vilain_tamp.world.state import WorldState

#: how far (rad) a motion may start from where the replayed arm stands
CONTINUITY_TOLERANCE = 1e-5

_Answer = TypeVar("_Answer")


@dataclass(frozen=True)
class ReplayReport:
    """What the replay found: the violations (empty when the solution holds) and the effort:
    `checks` collision queries answered for `covered` configurations along the motions (the
    rest known free from a clearance, world/clearance.py) plus the scene-change states."""

    violations: tuple[Failure, ...]
    checks: int
    end: WorldState | None
    covered: int = 0

    @property
    def ok(self) -> bool:
        return not self.violations


@dataclass(frozen=True)
class ContactScope:
    """What a contact may be judged against: the step being executed and the world around it."""

    step: StepRef
    state: WorldState  # the replayed world now
    before: WorldState  # the replayed world when the step began


def inadmissible_contact(world: MotionWorld, pair: Sequence[str], scope: ContactScope | None = None) -> str | None:
    """Why an allowed pair is not a contact a stage may allow, or None if it is admissible.

    Without a scope only the kind of pair is judged (an object with a support, a gripper link,
    or a tool with a food). With the step and the world: the support must be the one the
    object stands (or stood, when the step began) on or one the step names; the gripper must
    belong to the step's arm or to the arm holding the object; a tool may touch only the food
    the step slices.
    """
    model = world.model
    a, b = pair[0], pair[-1]
    objects = model.objects
    for x, y in ((a, b), (b, a)):
        if x not in objects:
            continue
        if y in model.part_of:
            return f"{x} may not touch {y}: walls and rims are never allowed contacts"
        if y in model.support_names():
            return None if scope is None else _support_in_scope(x, y, scope)
        owner = next((r for r in model.robots if y in model.gripper_links(r) or y == f"{r}_gripper"), None)
        if owner is not None:
            return None if scope is None else _gripper_in_scope(x, y, owner, scope)
        if y in objects:
            kinds = {objects[x].kind, objects[y].kind}
            if "tool" in kinds and kinds & {"food", "slices"}:
                return None if scope is None else _cut_in_scope(world, x, y, scope)
            return f"{x} may not touch {y}: two objects touch only when a tool cuts a food"
        return f"{x} may not touch {y}: an object touches only its support, a gripper or (a tool) the food it cuts"
    return f"{a} may not touch {b}: neither is a movable object"


def _support_in_scope(obj: str, support: str, scope: ContactScope) -> str | None:
    known = {scope.state.supports.get(obj), scope.before.supports.get(obj), *scope.step.args}
    if support in known:
        return None
    return f"{obj} may not touch {support}: it neither stands there nor does '{scope.step.text()}' name it"


def _gripper_in_scope(obj: str, link: str, robot: str, scope: ContactScope) -> str | None:
    arms = {scope.step.args[0] if scope.step.args else None}
    for state in (scope.state, scope.before):
        arms |= {state.attached_to(obj), state.fixtured_by(obj)}
    if robot in arms:
        return None
    return f"{obj} may not touch {link}: {robot} neither acts in '{scope.step.text()}' nor holds the {obj}"


def _cut_in_scope(world: MotionWorld, x: str, y: str, scope: ContactScope) -> str | None:
    step = scope.step
    objects = world.model.objects
    names = {x, y} | {objects[n].source for n in (x, y) if objects[n].source}
    spec = known_skill(step.action)
    if spec is not None and spec.cuts is not None and len(step.args) > max(spec.cuts) \
            and {step.args[spec.cuts[0]], step.args[spec.cuts[1]]} <= names:
        return None
    return f"{x} may not touch {y}: a tool touches a food only in the step that slices it with that tool"


def replay_solution(world: MotionWorld, start: WorldState, segments: Sequence[Segment],
                    max_travel: float | None = None, angle_step: float | None = None,
                    steps: Sequence[StepRef] | None = None, exhaustive: bool = False) -> ReplayReport:
    """Replay `segments` from `start` and check them (see the module docstring).

    `max_travel` (m) defaults to the world's; `angle_step` (rad), if given, also caps every
    joint's change between two checks (the dense acceptance test uses 1 mm and 0.1 degree).
    `steps`, the plan the segments realise, lets each allowed contact be judged against its
    step (segments name their action container `<action>_<index>`). `exhaustive` queries every
    configuration with the plain checker instead of walking by clearance (world/clearance.py):
    the same verdicts, a check that shares nothing with the clearance code. The replay checks with a
    collision checker of its own, so nothing the planner cached is reused.
    """
    world = MotionWorld(world.model, max_travel=world.max_travel)
    by_name = {f"{s.action}_{s.index}": s for s in steps or ()}
    step_start: dict[str, WorldState] = {}
    state = start
    checks = covered = 0
    violations: list[Failure] = []

    def counted(query: Callable[[np.ndarray], _Answer]) -> Callable[[np.ndarray], _Answer]:
        """`query`, counting each configuration it answers in `checks`."""
        def answer(q: np.ndarray) -> _Answer:
            nonlocal checks
            checks += 1
            return query(q)
        return answer

    def violation(seg: Segment, comment: str, pairs: tuple[tuple[str, str], ...] = (),
                  config: Sequence[float] | None = None, **details: Any) -> None:
        parts = world.parts(pairs[0]) if pairs else None
        violations.append(Failure(stage_path=seg.stage_path, kind=FailureKind.VALIDATION, comment=comment,
                                  robot=seg.robot, collisions=pairs, stage_type="Replay", details=details,
                                  parts=parts, config=tuple(config) if config is not None else None,
                                  location=wall_hit(parts)))

    for index, seg in enumerate(segments):
        step = by_name.get(seg.stage_path[1]) if len(seg.stage_path) > 1 else None
        if step is not None:
            step_start.setdefault(seg.stage_path[1], state)
        if seg.events:
            try:
                state = apply_events(state, seg.events)
            except (KeyError, ValueError) as error:
                violation(seg, f"scene event does not fit the replayed state: {error}", segment=index)
                return ReplayReport(tuple(violations), checks, None, covered)
            for event in seg.events:
                why = _release_unstable(world, state, event)
                if why is not None:
                    violation(seg, why, segment=index)
        scope = ContactScope(step, state, step_start[seg.stage_path[1]]) if step is not None else None
        for pair in seg.allowed:
            why = inadmissible_contact(world, pair, scope)
            if why is not None:
                violation(seg, f"inadmissible allowed contact: {why}", segment=index)
        if seg.context is not None:
            differs = _differs(state, seg.context)
            if differs:
                violation(seg, f"the replayed world differs from the planner's after this stage: {differs}", segment=index)
        scoped = _with_allowed(state, seg.allowed)
        if not seg.waypoints:
            checks += 1
            covered += 1
            pairs = world.colliding_pairs(scoped)
            if pairs:
                violation(seg, collision_comment(pairs) + " (after the scene change)", pairs, segment=index)
            continue
        robot = seg.robot
        if robot is None:
            violation(seg, "a motion without a robot", segment=index)
            continue
        first = np.asarray(seg.waypoints[0], float)
        jump = float(np.max(np.abs(first - state.joint_values(robot))))
        if jump > CONTINUITY_TOLERANCE:
            violation(seg, f"the motion starts {jump:.4f} rad away from where {robot} stands", segment=index, jump=jump)
        resolution = world.resolution(scoped, robot, max_travel)
        if angle_step is not None:
            resolution = _capped(resolution, angle_step)
        path = [np.asarray(q, float) for q in seg.waypoints]
        covered += 1 + sum(max(1, int(resolution(qa, qb))) for qa, qb in zip(path, path[1:]))
        if exhaustive:
            bad = first_invalid(path, counted(world.validity(scoped, robot)), resolution)
        else:
            bad = first_blocked(path, counted(world.clearance(scoped, robot)), resolution, world.travel(scoped, robot))
        if bad is not None:
            pairs = world.colliding_pairs(scoped.with_joints(robot, bad))
            violation(seg, collision_comment(pairs) + " (found by the dense replay)", pairs, segment=index,
                      config=[round(float(v), 6) for v in bad])
        state = state.with_joints(robot, path[-1])
    return ReplayReport(tuple(violations), checks, state, covered)


def _capped(coarse: Resolution, angle_step: float) -> Resolution:
    """`coarse`, with as many more sub-steps as it takes for no joint to turn more than `angle_step`
    (rad) between two checks: both bounds hold."""
    def steps(q0: np.ndarray, q1: np.ndarray) -> int:
        return max(coarse(q0, q1), int(np.ceil(np.max(np.abs(np.asarray(q1) - np.asarray(q0))) / angle_step)))
    return steps


def _release_unstable(world: MotionWorld, state: WorldState, event: SceneEvent) -> str | None:
    """Why an object let go on a location does not come to rest there (the placement judgement
    of motion/placement.py, on the replayed world), or None. A knife put back into its holder's
    slot is not judged: it goes back to the exact pose it was taken from."""
    if event.kind != "detach" or not event.on or not world.scene.has(event.on):
        return None
    try:
        location = world.scene.location(event.on)
    except KeyError:  # a fixture, not a location
        return None
    if location.kind == "holder":
        return None
    verdict = judge_release(world, state, event.name, event.on, state.object_pose(event.name))
    return None if verdict.stable else f"the released object does not come to rest: {verdict.comment}"


def _differs(replayed: WorldState, planned: WorldState) -> str:
    """What the replayed state holds differently from the planner's (arm joints aside), or ''."""
    if {n: a.robot for n, a in replayed.attachments.items()} != {n: a.robot for n, a in planned.attachments.items()}:
        return "who holds what"
    if dict(replayed.supports) != dict(planned.supports):
        return "what stands where"
    if dict(replayed.fixtured) != dict(planned.fixtured):
        return "what is held down"
    if replayed.present != planned.present:
        return "which objects exist"
    if any(abs(replayed.grippers[r] - planned.grippers[r]) > 1e-9 for r in replayed.grippers):
        return "gripper openings"
    return ""


def _with_allowed(state: WorldState, pairs: Sequence[Sequence[str]]) -> WorldState:
    """The replayed state with exactly the segment's recorded extra contacts allowed."""
    for pair in list(state.allowed):
        names = sorted(pair)
        state = state.without_allowed(names[0], names[-1])
    for contact in pairs:
        state = state.with_allowed(contact[0], contact[-1])
    return state
