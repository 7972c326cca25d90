"""The typed parts of failures and feedback (contract/measures.py): what the other layers decide
and draw by is a field, its JSON stays the `details` keys records always had, records written
before the fields read into them, and a malformed part is refused naming where it is."""

from __future__ import annotations

import json

import pytest

from vilain_tamp.contract import (
    Failure,
    FailureKind,
    Feedback,
    FeedbackKind,
    FeedbackSource,
    FitMeasure,
    Issue,
    StateMismatch,
)

POSE = ((1.0, 0.0, 0.0, 0.4), (0.0, 1.0, 0.0, -0.1), (0.0, 0.0, 1.0, 0.9), (0.0, 0.0, 0.0, 1.0))
GOAL_Q = (0.1, -1.2, 1.3, -1.5, -1.57, 0.2)


def _no_room() -> Failure:
    return Failure(("plan", "place_2", "check fit"), FailureKind.NO_ROOM, "no room on the bowl", robot="a_bot",
                   objects=("carrot", "bowl"), location="bowl",
                   fit=FitMeasure("bowl", (0.17, 0.03), (0.144, 0.144), ("apple",), no_room=True),
                   details={"checked": 12})


def _mismatch() -> Failure:
    return Failure(("plan", "pick_1", "check arguments"), FailureKind.STATE_MISMATCH, "contradicts the world",
                   objects=("cucumber",),
                   mismatch=StateMismatch("cucumber", "on tray", "held by b_bot", expected_on="tray", holder="b_bot",
                                          hold="held"))


def _geometric() -> Failure:
    return Failure(("plan", "pick_1", "compute ik"), FailureKind.NO_IK, "no IK", robot="a_bot", target_tcp=POSE,
                   goal_q=GOAL_Q, details={"fraction": 0.4})


def _motion_feedback() -> Feedback:
    return Feedback(FeedbackSource.MOTION, FeedbackKind.MOTION_FAILURE, "s", "t", "m",
                    failures=(_no_room(), _mismatch(), _geometric()), failed_step=2, failed_action="place",
                    robot="b_bot", step_robot="a_bot", budget_exhausted="time budget exhausted",
                    stop_reason="wall clock", perceived=(("apple", "the apple was perceived on the tray"),))


def test_the_typed_parts_round_trip_through_json_under_their_old_detail_keys():
    feedback = _motion_feedback()
    data = json.loads(json.dumps(feedback.to_dict()))
    assert data["details"] == {"step_robot": "a_bot", "budget_exhausted": "time budget exhausted",
                               "stop_reason": "wall clock", "perceived": {"apple": "the apple was perceived on the tray"}}
    no_room, mismatch, geometric = (f["details"] for f in data["failures"])
    assert no_room == {"checked": 12, "location": "bowl", "object_extent": [0.17, 0.03],
                       "usable_extent": [0.144, 0.144], "occupied_by": ["apple"], "no_room": True}
    assert mismatch == {"object": "cucumber", "expected": "on tray", "actual": "held by b_bot", "expected_on": "tray",
                        "holder": "b_bot", "hold": "held"}
    assert geometric == {"fraction": 0.4, "target_tcp": [list(row) for row in POSE], "goal_q": list(GOAL_Q)}
    again = Feedback.from_dict(data)
    assert again.to_dict() == feedback.to_dict()
    assert again.step_robot == "a_bot" and again.perceived == feedback.perceived
    assert [f.fit for f in again.failures] == [_no_room().fit, None, None]
    assert again.failures[1].mismatch == _mismatch().mismatch
    assert again.failures[2].target_tcp == POSE and again.failures[2].goal_q == GOAL_Q
    assert again.failures[2].details == {"fraction": 0.4}  # free-form extras stay in details


def test_the_task_planners_issues_are_typed_and_an_empty_list_is_not_none():
    issue = Issue("unknown_predicate", "no predicate HandEmtpy", 4, 7, "HandEmtpy", "HandEmpty")
    feedback = Feedback("task_planner", "invalid_problem", "", "", "m", issues=(issue,), details={"status": "invalid_input"})
    data = json.loads(json.dumps(feedback.to_dict()))
    assert data["details"] == {"status": "invalid_input", "issues": [issue.to_dict()]}
    assert Feedback.from_dict(data).issues == (issue,)
    none_found = Feedback("task_planner", "invalid_problem", "", "", "m", issues=())
    assert Feedback.from_dict(none_found.to_dict()).issues == ()
    assert Feedback("task_planner", "unsolvable", "", "", "m").issues is None


def test_records_written_before_the_fields_read_into_them():
    stored = {"source": "motion", "kind": "motion_failure", "summary": "", "trace": "", "message": "m",
              "details": {"step_robot": "a_bot", "budget_exhausted": "stopped", "perceived": {"apple": "on tray"}},
              "failures": [
                  {"stage_path": ["plan", "place_2", "check fit"], "kind": "no_room", "comment": "c",
                   "objects": ["carrot", "bowl"],
                   "details": {"location": "bowl", "object_extent": [0.17, 0.03], "occupied_by": ["apple"],
                               "checked": 3}},
                  {"stage_path": ["plan", "pick_1", "check arguments"], "kind": "state_mismatch", "comment": "c",
                   "objects": ["cucumber"], "details": {"expected": "on tray", "actual": "not in the scene",
                                                        "present": False}},
                  {"stage_path": ["plan", "pick_1", "compute ik"], "kind": "no_ik", "comment": "c",
                   "details": {"target_tcp": [list(row) for row in POSE], "q": list(GOAL_Q)}},
              ]}
    feedback = Feedback.from_dict(stored)
    assert (feedback.step_robot, feedback.budget_exhausted, feedback.perceived) == ("a_bot", "stopped", (("apple", "on tray"),))
    fit, mismatch, geometric = feedback.failures
    assert fit.fit == FitMeasure("bowl", (0.17, 0.03), (), ("apple",)) and fit.details == {"checked": 3}
    assert mismatch.mismatch == StateMismatch("cucumber", "on tray", "not in the scene", present=False)
    assert geometric.target_tcp == POSE and geometric.config == GOAL_Q and geometric.details == {}
    grounding = Feedback.from_dict({"source": "grounding", "kind": "unknown_object", "summary": "", "trace": "",
                                    "message": "m", "details": {"unknown_objects": ["melon"]}})
    assert grounding.unknown_objects == ("melon",)


def test_details_given_to_a_new_record_are_read_into_the_fields_too():
    failure = Failure(("plan",), "no_path", "c", details={"goal_q": list(GOAL_Q), "depth": 0.01})
    assert failure.goal_q == GOAL_Q and failure.details == {"depth": 0.01}
    feedback = Feedback("motion", "motion_failure", "", "", "m",
                        details={"object": "apple", "expected": "held by a_bot", "actual": "on tray"})
    assert feedback.mismatch == StateMismatch("apple", "held by a_bot", "on tray") and feedback.details == {}
    kept = Failure(("plan",), "collision", "c", details={"object": "apple"})  # no mismatch without `actual`
    assert kept.mismatch is None and kept.details == {"object": "apple"}


@pytest.mark.parametrize(("part", "value", "message"), [
    ("target_tcp", [[1, 0, 0], [0, 1, 0], [0, 0, 1]], r"failures\[0\]\.details\.target_tcp: expected a 4 x 4 pose"),
    ("target_tcp", [[1, 0, 0, "x"]] * 4, r"failures\[0\]\.details\.target_tcp\[0\]: expected a list of 4 finite numbers"),
    ("goal_q", "home", r"failures\[0\]\.details\.goal_q: expected a list of finite numbers"),
    ("occupied_by", "apple", r"failures\[0\]\.details\.occupied_by: expected a list of names"),
    ("no_room", "yes", r"failures\[0\]\.details\.no_room: expected true or false"),
    ("actual", 3, r"failures\[0\]\.details\.actual: expected text"),
    ("world", ["on", "tray"], r"failures\[0\]\.details\.world: expected text"),
])
def test_a_malformed_part_of_a_stored_failure_is_refused_naming_it(part, value, message):
    data = _motion_feedback().to_dict()
    data["failures"][0]["details"][part] = value
    with pytest.raises(ValueError, match=message):
        Feedback.from_dict(data, "attempts[1].feedback")


@pytest.mark.parametrize(("part", "value", "message"), [
    ("issues", {"kind": "x"}, r"attempts\[1\]\.feedback\.details\.issues: expected a list of issues"),
    ("issues", [{"message": "no kind"}], r"details\.issues\[0\]\.kind: expected the issue's kind"),
    ("issues", [{"kind": "k", "line": "four"}], r"details\.issues\[0\]\.line: expected a whole number"),
    ("perceived", ["on tray"], r"details\.perceived: expected an object of sentences by object name"),
    ("step_robot", 1, r"details\.step_robot: expected text"),
    ("unknown_objects", "melon", r"details\.unknown_objects: expected a list of names"),
])
def test_a_malformed_part_of_a_stored_feedback_is_refused_naming_it(part, value, message):
    data = _motion_feedback().to_dict()
    data["details"][part] = value
    with pytest.raises(ValueError, match=message):
        Feedback.from_dict(data, "attempts[1].feedback")


def test_details_that_are_not_an_object_are_refused():
    data = _motion_feedback().to_dict()
    data["details"] = ["step_robot", "a_bot"]
    with pytest.raises(ValueError, match=r"feedback\.details: expected an object, got list"):
        Feedback.from_dict(data)
