"""Feedback at three levels, rendered from the stored failures of a planned stage tree.

(a) the summary of stages with complete failures, as an indented tree with failure comments;
(b) the execution trace of the symbolic plan with `[FAILURE]` on the failed step;
(c) a synthesized message naming the action, the arm, the objects and the reason.
The paper's Fig. "Motion Planning Failure Feedback" shows the same three parts. The record
type, `Feedback`, lives in `vilain_tamp.contract` with the task planner's and execution's.

With the failures the feedback stores the moment: for each stage the summary shows that failed
itself, the world that stage started from, as a `WorldSnapshot` (each distinct world once, named
by its failures' `moment` index), so that whoever draws the failure (the episode page, the
viewer) needs the record only, not another search.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import replace
from typing import Mapping, Sequence

from vilain_tamp.contract.failures import PLACEMENT_KINDS, Failure, FailureKind, Parts
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.contract.world_snapshot import WorldSnapshot
from vilain_tamp.motion.containers import ActionContainer, Serial, StepRef
from vilain_tamp.motion.core import Stage
from vilain_tamp.motion.skills import known_skill
from vilain_tamp.world.state import WorldState


def render_trace(steps: Sequence[StepRef], failed_step: int | None) -> str:
    """Level (b): the symbolic plan, numbered, with `[FAILURE]` on the failed step."""
    lines = []
    for step in steps:
        mark = " [FAILURE]" if step.index == failed_step else ""
        lines.append(f" {step.index}) {step.text()}{mark}")
    return "\n".join(lines)


def complete_failures(stage: Stage) -> bool:
    """A stage that found no solution and failed itself or in a child (MTC's "complete failure")."""
    return not stage.solutions and (bool(stage.failures) or any(complete_failures(c) for c in stage.children))


def render_summary(stage: Stage) -> str:
    """Level (a): the stages with complete failures below `stage`, as an indented tree."""
    lines = ["Summary of stages with complete failures:"]
    _summarise(stage, 0, lines)
    return "\n".join(lines)


def _summarise(stage: Stage, depth: int, lines: list[str]) -> None:
    arrow = "" if depth == 0 else "  " * (depth - 1) + "-> "
    counts = f" [{stage.calls} attempt{'s' if stage.calls != 1 else ''}, {len(stage.failures)} failed]" if stage.failures else ""
    lines.append(f"{arrow}{stage.name} ({stage.type_name}){counts}")
    if stage.failures:
        comments = Counter(f.comment for f in stage.failures)
        rendered = "; ".join(c if n == 1 else f"{c} (x{n})" for c, n in comments.most_common(4))
        more = len(comments) - 4
        if more > 0:
            rendered += f"; and {more} other comment{'s' if more > 1 else ''}"
        lines.append("  " * depth + "  Failure comments: " + rendered)
    for child in stage.children:
        if complete_failures(child):
            _summarise(child, depth + 1, lines)


def _summarised(stage: Stage) -> list[Stage]:
    """The stages `render_summary` shows below `stage` (itself included), in the same order."""
    shown = [stage]
    for child in stage.children:
        if complete_failures(child):
            shown += _summarised(child)
    return shown


def decisive_stages(action: Stage) -> list[Stage]:
    """The stages whose failures the summary shows: failed themselves, under ancestors that failed
    completely too (a fallback that failed inside a transit that found a path does not explain
    the action's failure), in the summary's order."""
    return [stage for stage in _summarised(action) if stage.failures]


def stage_input(stage: Stage, start: WorldState) -> WorldState:
    """The world the stage was last asked to extend: the last outcome of the stage before it in
    its serial parent, else what its parent started from (alternatives share their input);
    `start` is what the root started from."""
    parent = stage.parent
    if parent is None:
        return start
    if isinstance(parent, Serial):
        index = parent.children.index(stage)
        if index > 0 and parent.children[index - 1].solutions:
            world: WorldState = parent.children[index - 1].solutions[-1].state.world
            return world
    return stage_input(parent, start)


def _with_moments(failed: Stage, start: WorldState) -> tuple[list[Failure], tuple[WorldSnapshot, ...]]:
    """The failures below `failed`, those of its decisive stages naming the stored world their
    stage started from; and those worlds, each distinct one once, in the order first named."""
    moments: list[WorldSnapshot] = []
    index_of: dict[int, int] = {}  # id(stage) -> its moment
    for stage in decisive_stages(failed):
        snapshot = stage_input(stage, start).snapshot()
        if snapshot not in moments:
            moments.append(snapshot)
        index_of[id(stage)] = moments.index(snapshot)
    failures = [replace(f, moment=index_of[id(s)]) if id(s) in index_of else f for s in failed.walk() for f in s.failures]
    return failures, tuple(moments)


def choose_reason(failures: Sequence[Failure]) -> Failure | None:
    """The failure that best explains an action's failure.

    A contradiction between the step and the world, or an object that comes to rest nowhere in its
    target (PLACEMENT_KINDS), explains everything after it, so those come first; then a collision of a reachable pose, which says
    more than an unreachable one (the most frequent pair); then the most frequent other kind.
    Budget stops last.
    """
    if not failures:
        return None
    # a transit that found no path at all is the reason even when its straight tries collided:
    # the collisions say why the straight lines failed, not why the arm could not get there
    for kinds in ({FailureKind.STATE_MISMATCH}, PLACEMENT_KINDS, {FailureKind.NO_PATH}):
        decisive = next((f for f in failures if f.kind in kinds), None)
        if decisive is not None:
            return decisive
    collisions = [f for f in failures if f.kind is FailureKind.COLLISION and f.collisions]
    if collisions:
        pairs = Counter(f.collisions[0] for f in collisions)
        top = pairs.most_common(1)[0][0]
        return next(f for f in collisions if f.collisions[0] == top)
    ranked = Counter(f.kind for f in failures if f.kind is not FailureKind.BUDGET)
    if ranked:
        kind = ranked.most_common(1)[0][0]
        return next(f for f in failures if f.kind == kind)
    return failures[0]


def top_collision(failures: Sequence[Failure]) -> tuple[str, str] | None:
    """The most frequent first colliding pair among the failures, if any collided."""
    pairs = Counter(f.collisions[0] for f in failures if f.collisions)
    return pairs.most_common(1)[0][0] if pairs else None


def _parts_of(pair: tuple[str, str] | None, failures: Sequence[Failure]) -> Parts | None:
    """What the bodies of a failure's first colliding pair are, in symbols (`Failure.parts`)."""
    return next((f.parts for f in failures if f.collisions and f.collisions[0] == pair), None) if pair else None


def reason_sentence(reason: Failure, step: StepRef, collision: tuple[str, str] | None = None) -> str:
    """Why, in words, from the chosen failure record (`collision`: the pair behind a no_path)."""
    robot = reason.robot or (step.args[0] if step.args else "the robot")
    if reason.kind is FailureKind.COLLISION and reason.collisions:
        a, b = reason.collisions[0]
        where = f" when {reason.stage_path[-1]}" if reason.stage_type == "ModifyPlanningScene" else ""
        return f"there is a collision between {a} and {b}{where}"
    if reason.kind is FailureKind.NO_IK:
        if len(reason.objects) >= 2:
            what = f"the {reason.objects[0]} at the {reason.objects[1]}"
        else:
            what = f"the {reason.objects[0]}" if reason.objects else "the target"
        return f"{robot} cannot reach {what}: no inverse kinematics solution exists for any candidate pose"
    if reason.kind is FailureKind.CARTESIAN_INCOMPLETE:
        return f"the straight-line motion of {robot} could not be completed ({reason.comment})"
    if reason.kind is FailureKind.NO_PATH:
        blocked = f"; the straight paths collide between {collision[0]} and {collision[1]}" if collision else ""
        return f"no collision-free path was found for {robot} ({reason.comment}){blocked}"
    if reason.kind is FailureKind.SKILL_POSE_INFEASIBLE:
        return f"the start or end pose of the learned skill is infeasible for {robot} ({reason.comment})"
    if reason.kind is FailureKind.STATE_MISMATCH:
        mismatch = reason.mismatch
        fact = (f" (the problem assumes '{mismatch.expected}', the world has '{mismatch.actual}')"
                if mismatch is not None and mismatch.actual else "")
        return f"the action's arguments contradict the world: {reason.comment.split(': ', 1)[-1]}{fact}"
    if reason.kind in PLACEMENT_KINDS:
        return reason.comment + "; another location must be used"
    return reason.comment


def failed_action_sentence(step: StepRef) -> str:
    """"<robot> failed to <the skill's phrase>." (the step's text when no skill phrases it)."""
    robot = step.args[0] if step.args else "the robot"
    spec = known_skill(step.action)
    sentence = spec.sentence(tuple(step.args)) if spec is not None else None
    if sentence is None:  # an undeclared action, or a step with fewer arguments than its action has
        return f"{robot} failed to perform '{step.text()}'."
    return f"{robot} failed to {sentence}."


def motion_feedback(root: Stage, steps: Sequence[StepRef], budget_note: str | None = None,
                    stop_reason: str | None = None, start: WorldState | None = None) -> Feedback:
    """Build the three-level feedback for a plan whose stage tree found no solution.

    `budget_note` and `stop_reason` say why the search stopped early, if it did (MotionResult's
    `budget_exhausted` and `stop_reason`: a counted budget, or the wall-clock safety limit).
    `start`, the world the search started from, lets the feedback store the moments of its
    decisive failures (without it, none are stored).

    The failed step is the furthest action the search reached without a solution: every
    action before it had solutions, and none of them could be continued past it.
    """
    actions = [s for s in root.walk() if isinstance(s, ActionContainer)]
    failed = None
    for action in actions:
        if action.calls and not action.solutions:
            failed = action if failed is None or action.step.index > failed.step.index else failed
    if failed is None:  # nothing was even attempted, or everything ran out of budget
        failed = next((a for a in reversed(actions) if a.calls), actions[0] if actions else None)
    if failed is None:
        return Feedback(FeedbackSource.MOTION, FeedbackKind.MOTION_FAILURE, "", "", "Motion planning has failed: the plan has no actions.")
    step = failed.step
    moments: tuple[WorldSnapshot, ...] | None = None
    if start is not None:
        failures, moments = _with_moments(failed, start)
    else:
        failures = [f for s in failed.walk() for f in s.failures]
    # the reason comes from the stages the summary shows (decisive_stages)
    decisive = [f for s in decisive_stages(failed) for f in s.failures]
    reason = choose_reason(decisive or failures)
    collision = (reason.collisions[0] if reason and reason.collisions
                 else top_collision(decisive or failures) if reason and reason.kind is FailureKind.NO_PATH else None)
    robot = step.args[0] if step.args else None
    lines = ["Motion planning has failed.", f"Motion failed during the '{step.action}' action.",
             "During motion planning, " + failed_action_sentence(step)]
    if reason is not None:
        lines.append("From the motion planner feedback, the reason for the action failure is because "
                     + reason_sentence(reason, step, collision) + ".")
    if budget_note:
        lines.append(f"The search stopped early: {budget_note}.")
    return Feedback(
        source=FeedbackSource.MOTION,
        kind=FeedbackKind.MOTION_FAILURE,
        summary=render_summary(failed),
        trace=render_trace(steps, step.index),
        message="\n".join(lines),
        failures=tuple(failures),
        failed_step=step.index,
        failed_action=step.action,
        robot=(reason.robot if reason and reason.robot else robot),
        objects=tuple(step.args[1:]),
        reason=reason.kind if reason else None,
        collision=collision,
        parts=_parts_of(collision, [reason, *failures] if reason else failures),
        step_robot=robot,
        budget_exhausted=budget_note or None,
        stop_reason=stop_reason or None,
        moments=moments,
    )


def validation_feedback(violations: Sequence[Failure], steps: Sequence[StepRef]) -> Feedback:
    """Feedback for a solution the dense replay rejected (motion/validation.py): a planner bug
    surfaced as a failure, naming the step and the first violation."""
    first = violations[0]
    action = first.stage_path[1] if len(first.stage_path) > 1 else ""
    index = next((s.index for s in steps if f"{s.action}_{s.index}" == action), None)
    step = next((s for s in steps if s.index == index), None)
    lines = ["Motion planning has failed.",
             "The re-validation of the finished solution found a violation"
             + (f" in the '{step.action}' action (step {index})" if step else "") + ": " + first.comment + "."]
    if len(violations) > 1:
        lines.append(f"({len(violations) - 1} more violation{'s' if len(violations) > 2 else ''} found.)")
    return Feedback(
        source=FeedbackSource.MOTION, kind=FeedbackKind.VALIDATION, summary="", trace=render_trace(steps, index), message="\n".join(lines),
        failures=tuple(violations), failed_step=index, failed_action=step.action if step else None,
        robot=first.robot, objects=tuple(step.args[1:]) if step else (), reason=FailureKind.VALIDATION,
        collision=first.collisions[0] if first.collisions else None, parts=first.parts,
    )


def with_perceived(feedback: Feedback | None, perceived: Mapping[str, str]) -> Feedback | None:
    """Motion feedback that says where its perceived objects were thought to be.

    The sentences of the objects the feedback names (all perceived ones when it names none) go
    in `perceived` and after the message, in a new record; other feedback is returned
    as it is."""
    if feedback is None or not perceived or feedback.source is not FeedbackSource.MOTION:
        return feedback
    named = [name for name in feedback.objects if name in perceived] or sorted(perceived)
    sentences = {name: perceived[name] for name in named}
    return replace(feedback, perceived=tuple(sentences.items()),
                   message=feedback.message.rstrip() + " Perceived poses: " + "; ".join(sentences.values()) + ".")
