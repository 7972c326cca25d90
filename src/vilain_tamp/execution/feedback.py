"""Execution failures rendered as the paper's three feedback levels.

An `ExecutionFailure` is the record (effects.py); this renders it as the `Feedback` every other
failure is (the stages or checks that failed, the plan with `[FAILURE]` on the step, a message
naming the action, the arm, the objects and the reason), so the corrective loop, the episode
record and a person read execution failures the way they read planning failures.
"""

from __future__ import annotations

from typing import Sequence

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.execution.effects import ExecutionFailure
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.feedback import failed_action_sentence, render_trace
from vilain_tamp.symbolic.plans import PlanStep

__all__ = ["execution_feedback"]

_REASONS = {
    FailureKind.EFFECT_VIOLATED: "an effect of the action does not hold in the world the camera shows",
    FailureKind.REPLAN_FAILED: "the world deviated from the plan and no motion plan exists from the observed state",
    FailureKind.SKILL_END_NOT_REACHED: "the learned skill halted before its end pose",
}


def execution_feedback(failure: ExecutionFailure, steps: Sequence[PlanStep]) -> Feedback:
    """The feedback of one execution failure of the plan `steps`."""
    refs = [StepRef(i, s.action, tuple(s.args)) for i, s in enumerate(steps, 1)]
    step = refs[failure.position - 1] if 0 < failure.position <= len(refs) else None
    replan = failure.replan_feedback
    summary = [f"Execution failures:\n step {failure.position} {failure.action}: expected {failure.expected}"]
    if replan is not None:  # the motion planner's own three levels, from the observed state
        summary.append("Replanning from the observed state:\n" + (replan.summary or replan.message))
    else:
        summary[0] += f"; observed {failure.observed}"
    why = _REASONS.get(failure.reason, failure.reason.replace("_", " "))
    lines = ["Execution has failed.",
             f"Execution failed during the '{step.action if step else failure.action}' action (step {failure.position})."]
    if step is not None:
        lines.append("While executing, " + failed_action_sentence(step))
    if replan is not None:
        lines.append(f"The reason is that {why}: " + replan.message.replace("\n", " "))
    else:
        lines.append(f"The reason is that {why}: expected {failure.expected}, the camera shows {failure.observed}.")
    return Feedback(
        source=FeedbackSource.EXECUTION,
        kind=FeedbackKind.EXECUTION_FAILURE,
        summary="\n\n".join(summary),
        trace=render_trace(refs, failure.position),
        message="\n".join(lines),
        failed_step=failure.position,
        failed_action=step.action if step else None,
        robot=step.args[0] if step and step.args else None,
        objects=tuple(step.args[1:]) if step else (),
        reason=failure.reason,
        details={"expected": failure.expected, "observed": failure.observed, **failure.written_details()},
    )
