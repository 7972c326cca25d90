"""The shared records (vilain_tamp.contract): kinds are enums checked where a record is made, and
records survive their JSON form unchanged."""

from __future__ import annotations

import json

import pytest

from vilain_tamp.contract import ExecutionClass, Failure, FailureKind, Feedback, FeedbackKind, FeedbackSource


def test_a_failure_kind_given_as_text_becomes_its_enum_and_a_typo_is_refused():
    failure = Failure(("plan", "pick_1", "compute ik"), "no_ik", "no IK solution", robot="a_bot")
    assert failure.kind is FailureKind.NO_IK and failure.kind == "no_ik"
    with pytest.raises(ValueError, match="no_ikk"):
        Failure(("plan",), "no_ikk", "typo")


def test_feedback_source_and_kind_are_checked_when_the_record_is_made():
    feedback = Feedback("motion", "motion_failure", "", "", "Motion planning has failed.")
    assert feedback.source is FeedbackSource.MOTION and feedback.kind is FeedbackKind.MOTION_FAILURE
    with pytest.raises(ValueError, match="motoin"):
        Feedback("motoin", "motion_failure", "", "", "m")
    with pytest.raises(ValueError, match="motion_fail"):
        Feedback("motion", "motion_fail", "", "", "m")


def test_records_round_trip_through_json_as_plain_strings():
    failure = Failure(("plan", "place_2", "lower object"), FailureKind.COLLISION, "Collision between 'a' and 'b'",
                      robot="b_bot", objects=("apple", "plate"), collisions=(("a", "b"),), stage_type="MoveRelative",
                      details={"depth": 0.01})
    feedback = Feedback(FeedbackSource.MOTION, FeedbackKind.MOTION_FAILURE, "summary", " 2) place [FAILURE]", "message",
                        failures=[failure], failed_step=2, failed_action="place", robot="b_bot", objects=("apple",),
                        reason=FailureKind.COLLISION.value, collision=("a", "b"), details={"step_robot": "b_bot"})
    text = json.dumps(feedback.to_dict())
    data = json.loads(text)
    assert data["source"] == "motion" and data["failures"][0]["kind"] == "collision"
    again = Feedback.from_dict(data)
    assert again.to_dict() == feedback.to_dict() and again.failures == (failure,)


def test_a_stored_record_with_an_unknown_kind_is_refused_not_guessed():
    data = Feedback("task_planner", "unsolvable", "", "", "no plan").to_dict()
    data["kind"] = "mystery"
    with pytest.raises(ValueError, match="mystery"):
        Feedback.from_dict(data)


def test_the_execution_classes_are_the_papers_a_and_b():
    assert (ExecutionClass.TRACKABLE.value, ExecutionClass.SKILL.value) == ("A", "B")
    assert ExecutionClass("B") is ExecutionClass.SKILL
