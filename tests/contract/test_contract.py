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


# ------------------------------------------------------------------------ the typed, symbolic records
def test_feedback_is_frozen_and_its_reason_a_failure_kind():
    import dataclasses

    from vilain_tamp.contract import Phase

    feedback = Feedback("execution", "execution_failure", "", "", "m", reason="replan_failed")
    assert feedback.reason is FailureKind.REPLAN_FAILED
    with pytest.raises(dataclasses.FrozenInstanceError):
        feedback.message = "changed"  # type: ignore[misc]  # the test: a frozen record refuses the write
    with pytest.raises(ValueError, match="replan_fail"):
        Feedback("execution", "execution_failure", "", "", "m", reason="replan_fail")
    assert Phase.APPROACH.half is Phase.GRASP and Phase.RELEASE.half is Phase.PLACE and Phase.HOME.half is None


def test_a_failure_written_before_config_existed_reads_its_configuration():
    stored = {"stage_path": ["plan", "pick_1", "compute ik"], "kind": "collision", "comment": "c",
              "collisions": [["a_bot_forearm_link", "table"]], "details": {"q": [0.1] * 6, "fraction": 0.5}}
    failure = Failure.from_dict(stored)
    assert failure.config == (0.1,) * 6 and failure.details == {"fraction": 0.5}
    assert failure.phase is None and failure.parts is None and failure.location is None
    assert Failure.from_dict(failure.to_dict()) == failure and Failure.from_dict(failure.to_dict()).config == failure.config


def test_stats_write_the_keys_episode_json_always_had():
    from vilain_tamp.contract import ActionStats, Stats

    task_only = Stats(task_planning_s=0.5, tp_attempts=1, planner_status="unsolvable", plan_length=0, total_s=0.6)
    assert task_only.to_dict() == {"task_planning_s": 0.5, "motion_planning_s": 0.0, "tp_attempts": 1, "mp_attempts": 0,
                                   "planner_status": "unsolvable", "planner_exit_code": None, "planner_limit": None,
                                   "plan_length": 0, "total_s": 0.6}
    motion = Stats(mp_attempts=1, stage_attempts=9, collision_queries=40, actions=(ActionStats("pick_1", "pick", 2, 1, 0.1),))
    assert motion.to_dict(times=False) == {"tp_attempts": 0, "mp_attempts": 1, "stage_attempts": 9, "collision_queries": 40,
                                           "budget_exhausted": None, "stop_reason": None,
                                           "actions": [{"name": "pick_1", "action": "pick", "calls": 2, "solutions": 1,
                                                        "time_s": 0.1}]}
    old = {"tp_attempts": 1, "mp_attempts": 0, "some_future_count": 3}  # a key this version does not know is kept
    assert Stats.from_dict(old).to_dict(times=False) == old
    assert Stats.from_dict(json.loads(json.dumps(motion.to_dict()))) == motion


def test_a_stop_writes_the_request_only_for_an_unavailable_model():
    from vilain_tamp.contract import Stop, StopKind

    stop = Stop("no_progress", "the revision changes nothing", 1)
    assert stop.kind is StopKind.NO_PROGRESS
    assert stop.to_dict() == {"kind": "no_progress", "message": "the revision changes nothing", "after_attempt": 1}
    model = Stop(StopKind.MODEL_UNAVAILABLE, "refused", -1, error_kind="auth", status=401, purpose="goal_estimator")
    assert set(model.to_dict()) == {"kind", "message", "error_kind", "status", "purpose", "after_attempt"}
    assert Stop.from_dict(model.to_dict()) == model and Stop.from_dict(stop.to_dict()) == stop


def test_a_skill_declaration_counts_every_index_with_the_robot_at_zero():
    from vilain_tamp.contract import Phase, Role, SkillDeclaration

    serve = SkillDeclaration("serve_food", ("robot", "food", "from", "to"), "serve the {1} from the {2} to the {3}",
                             implicated=((1, 3), (1, 2)), implicated_by_phase={"grasp": ((1, 2),)})
    assert serve.implicated_in(Phase.LIFT) == ((1, 2),) and serve.implicated_in(Phase.LOWER) == ((1, 3), (1, 2))
    step = ("b_bot", "carrot", "cutting_board", "bowl")  # the phrase counts from the robot too
    assert serve.sentence(step) == "serve the carrot from the cutting_board to the bowl"
    assert serve.sentence(step[:2]) is None
    with pytest.raises(ValueError, match="implicated index 0"):
        SkillDeclaration("pick", ("robot", "object", "location"), "pick the {1}", implicated=((0, 1),))
    assert SkillDeclaration("fixture", ("robot", "food", "ws"), "fixture the {1}", role="hold").role is Role.HOLD


def test_times_write_the_keys_episode_json_always_had_and_refuse_what_is_not_seconds():
    from vilain_tamp.contract.stats import Times

    attempt = Times(model_s=1.5, task_planning_s=0.25, motion_planning_s=2.0)
    assert attempt.to_dict() == {"model_s": 1.5, "task_planning_s": 0.25, "motion_planning_s": 2.0}
    episode = Times.summed([attempt, Times(model_s=0.5)], total_s=4.1234567)
    assert list(episode.to_dict()) == ["total_s", "model_s", "task_planning_s", "motion_planning_s"]
    assert episode == Times(2.0, 0.25, 2.0, 4.123457)
    assert Times.from_dict(json.loads(json.dumps(episode.to_dict()))) == episode
    assert Times.from_dict({"model_s": 1, "later_field_s": 3}) == Times(model_s=1.0)  # unknown keys: another version's
    with pytest.raises(ValueError, match=r"'attempt.time.model_s' must be a number of seconds, got 'fast'"):
        Times.from_dict({"model_s": "fast"}, "attempt.time")
    with pytest.raises(ValueError, match="'time' must be an object of seconds, got list"):
        Times.from_dict([1.0])
