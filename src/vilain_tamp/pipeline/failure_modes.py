"""The paper's four failure modes (Section V, Fig. "Failure modes"), from an episode record.

(1) nonexistent_object: the plan needs an object or location the scene does not have;
(2) manipulation_planning: the task planner found a plan the motion level could not realise;
(3) task_planning: the problem was invalid, unsolvable, or timed out (or no problem came);
(4) wrong_goal: a verified plan was found but it does not reach the ground-truth goal.
A successful episode has no failure mode.
"""

from __future__ import annotations

from typing import Any

FAILURE_MODES = ("nonexistent_object", "manipulation_planning", "task_planning", "wrong_goal")


def classify_failure(success: bool, plan_found: bool, goal_reached: bool | None,
                     last_feedback: dict[str, Any] | None) -> str | None:
    """The failure mode of an episode, judged on its last attempt."""
    if success:
        return None
    if plan_found:
        return "wrong_goal" if goal_reached is False else None
    if last_feedback is None:
        return "task_planning"
    source = last_feedback.get("source")
    if source == "grounding" or last_feedback.get("kind") == "unknown_object":
        return "nonexistent_object"
    if source == "motion":
        return "manipulation_planning"
    return "task_planning"
