"""An execution failure keeps a failed replan's feedback as a `Feedback`, not a dict: the record
writes it as `details.feedback` (where execution.json has always had it), it reads back equal,
and the three feedback levels are rendered from its fields."""

from __future__ import annotations

import json

import pytest

from vilain_tamp.contract import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.execution.effects import ExecutionFailure
from vilain_tamp.execution.feedback import execution_feedback
from vilain_tamp.symbolic.plans import PlanStep

STEPS = (PlanStep("pick", ("a_bot", "apple", "tray")), PlanStep("place", ("a_bot", "apple", "plate")))
REPLAN = Feedback(FeedbackSource.MOTION, FeedbackKind.MOTION_FAILURE, "pick_1 (Pick): 1 check failed", " 1) pick [FAILURE]",
                  "Motion planning has failed.\nThe apple is on cutting_board, not on tray.",
                  failed_step=1, failed_action="pick", robot="a_bot", reason=FailureKind.STATE_MISMATCH)


def _failed_replan(feedback: Feedback | None = REPLAN) -> ExecutionFailure:
    return ExecutionFailure(str(STEPS[0]), 1, "a motion plan from the observed state", "no motion plan",
                            reason=FailureKind.REPLAN_FAILED, replan_feedback=feedback)


def test_a_failed_replans_feedback_is_written_as_details_feedback_and_reads_back_equal():
    written = json.loads(json.dumps(_failed_replan().to_dict()))
    assert list(written) == ["action", "position", "expected", "observed", "reason", "kind", "details"]
    assert written["reason"] == "replan_failed" and written["kind"] == "execution_failure"
    assert written["details"] == {"feedback": REPLAN.to_dict()}
    assert Feedback.from_dict(written["details"]["feedback"]) == REPLAN


def test_a_failed_replan_without_feedback_writes_null_and_other_failures_write_no_feedback_key():
    assert _failed_replan(None).to_dict()["details"] == {"feedback": None}
    effect = ExecutionFailure(str(STEPS[1]), 2, "(At apple plate)", "the apple is on tray", details={"note": "n"})
    assert effect.to_dict()["details"] == {"note": "n"} and effect.replan_feedback is None


def test_the_execution_feedback_renders_the_replans_own_levels_from_its_fields():
    feedback = execution_feedback(_failed_replan(), STEPS)
    assert "Replanning from the observed state:\npick_1 (Pick): 1 check failed" in feedback.summary
    assert "Motion planning has failed. The apple is on cutting_board, not on tray." in feedback.message
    assert feedback.details["feedback"] == REPLAN.to_dict()  # in JSON where it always was
    assert Feedback.from_dict(json.loads(json.dumps(feedback.to_dict()))) == feedback


def test_replan_feedback_that_is_not_a_feedback_or_not_of_a_failed_replan_is_refused():
    with pytest.raises(TypeError, match="replan_feedback must be a Feedback, got dict"):
        _failed_replan(REPLAN.to_dict())  # type: ignore[arg-type]  # the malformed value under test
    with pytest.raises(ValueError, match="only a failed replan has replan feedback"):
        ExecutionFailure(str(STEPS[0]), 1, "e", "o", reason=FailureKind.EFFECT_VIOLATED, replan_feedback=REPLAN)
    with pytest.raises(ValueError, match="details.feedback is written from replan_feedback"):
        ExecutionFailure(str(STEPS[0]), 1, "e", "o", reason=FailureKind.REPLAN_FAILED,
                         details={"feedback": REPLAN.to_dict()})
