"""The paper's four failure modes (Section V, Fig. "Failure modes"), from an episode record.

(1) nonexistent_object: the plan needs an object or location the scene does not have;
(2) manipulation_planning: the task planner found a plan the motion level could not realise;
(3) task_planning: the problem was invalid, unsolvable, or timed out (or no problem came);
(4) wrong_goal: a verified plan was found but it does not reach the ground-truth goal.
A successful episode has no failure mode.

An episode the model endpoint could not serve (unreachable, rate limits or 5xx after the retries,
time-outs, the episode's model time used up, a rejected key, a replay miss) did not fail at
planning: its outcome is `model_unavailable`, which is not one of the four. Its last attempt
carries feedback from the source "model" (see `model_unavailable_feedback`), so every reader of a
record can tell it apart; `classify_failure` gives it no mode, and the sweep summary counts these
episodes separately and leaves them out of the rates.
"""

from __future__ import annotations

from typing import Any

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.contract.stop import Stop, StopKind

FAILURE_MODES = ("nonexistent_object", "manipulation_planning", "task_planning", "wrong_goal")
MODEL_UNAVAILABLE = FeedbackKind.MODEL_UNAVAILABLE.value


def classify_failure(success: bool, plan_found: bool, goal_reached: bool | None,
                     last_feedback: Feedback | None) -> str | None:
    """The failure mode of an episode, judged on its last attempt (None: success, or model_unavailable)."""
    if last_feedback is None:
        return failure_mode(success, plan_found, goal_reached, None, None)
    return failure_mode(success, plan_found, goal_reached, last_feedback.source.value, last_feedback.kind.value)


def failure_mode(success: bool, plan_found: bool, goal_reached: bool | None, source: str | None,
                 kind: str | None) -> str | None:
    """`classify_failure` from the last feedback's source and kind (None, None: no feedback), as a
    record's JSON has them: the evaluation judges records of any version with it."""
    if success:
        return None
    if plan_found:
        return "wrong_goal" if goal_reached is False else None
    if source is None:
        return "task_planning"
    if source == FeedbackSource.MODEL:
        return None
    if source == FeedbackSource.GROUNDING or kind == FeedbackKind.UNKNOWN_OBJECT:
        return "nonexistent_object"
    if source == FeedbackSource.MOTION:
        return "manipulation_planning"
    return "task_planning"


def model_unavailable_feedback(error: Any) -> Feedback:
    """The feedback of the attempt a `ModelError` ended (the error's kind, status and purpose
    go in `details` for people; the episode's `Stop` carries them as fields)."""
    details = {name: getattr(error, name, None) for name in ("kind", "status", "attempts", "purpose")}
    return Feedback(
        source=FeedbackSource.MODEL,
        kind=FeedbackKind.MODEL_UNAVAILABLE,
        summary="",
        trace="",
        message=f"The model could not be used, so the episode ends here: {error}",
        reason=FailureKind.MODEL_UNAVAILABLE,
        details={"error_" + name if name == "kind" else name: value for name, value in details.items()},
    )


def model_unavailable_stop(error: Any, after_attempt: int) -> Stop:
    """The record's `stop` for an episode a `ModelError` ended (`after_attempt` -1: before any)."""
    return Stop(StopKind.MODEL_UNAVAILABLE, str(error), after_attempt, error_kind=getattr(error, "kind", None),
                status=getattr(error, "status", None), purpose=getattr(error, "purpose", None))
