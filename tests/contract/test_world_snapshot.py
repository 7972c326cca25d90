"""The stored failure moment at the file boundary: `WorldSnapshot` and the feedback that holds them.

A snapshot written and read back is equal to itself; a record is input, so a malformed snapshot
(a short joint list, a pose that is not 4 x 4, a number that is text, an unknown field) is refused
with a ValueError saying where in the record, what was expected and what was found; a failure
naming a moment the feedback does not store is refused the same way; motion feedback written
before moments were stored reads with `moments` None, not an empty table.
"""

from __future__ import annotations

import copy
import json

import pytest

from vilain_tamp.contract.failures import Failure, FailureKind
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.contract.world_snapshot import HeldObject, WorldSnapshot

EYE = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0))
MOVED = ((1.0, 0.0, 0.0, 0.4), (0.0, 1.0, 0.0, -0.2), (0.0, 0.0, 1.0, 0.81), (0.0, 0.0, 0.0, 1.0))
SNAPSHOT = WorldSnapshot(
    joints={"a_bot": (0.1, -1.2, 1.3, -1.4, -1.5707963267948966, 0.1 + 0.2), "b_bot": (0.0,) * 6},
    grippers={"a_bot": 0.031, "b_bot": 0.085},
    poses={"plate": MOVED},
    supports={"plate": "table"},
    attachments={"apple": HeldObject("a_bot", EYE)},
    present=("apple", "plate"),
    allowed=(("a_bot", "table"),),
    fixtured={},
)


def _feedback(moments: tuple[WorldSnapshot, ...] | None, moment: int | None = 0) -> Feedback:
    failure = Failure(("plan", "place_2", "place_place_2", "compute ik"), FailureKind.NO_IK, "no IK solution",
                      robot="a_bot", moment=moment)
    return Feedback(FeedbackSource.MOTION, FeedbackKind.MOTION_FAILURE, "", "", "Motion planning has failed.",
                    failures=(failure,), failed_step=2, failed_action="place", reason=FailureKind.NO_IK, moments=moments)


def test_a_snapshot_through_json_is_equal_to_itself_bit_for_bit():
    again = WorldSnapshot.from_dict(json.loads(json.dumps(SNAPSHOT.to_dict())))
    assert again == SNAPSHOT
    assert again.joints["a_bot"][5] == 0.1 + 0.2  # 0.30000000000000004: floats are not rounded


def test_feedback_keeps_its_moments_and_each_failure_its_index():
    again = Feedback.from_dict(json.loads(json.dumps(_feedback((SNAPSHOT,)).to_dict())))
    assert again.moments == (SNAPSHOT,) and again.failures[0].moment == 0


def test_motion_feedback_written_before_moments_reads_with_none():
    data = _feedback(None, moment=None).to_dict()
    assert "moments" not in data and "moment" not in data["failures"][0]
    again = Feedback.from_dict(data)
    assert again.moments is None and again.failures[0].moment is None


def _broken(edit) -> dict:
    data = _feedback((SNAPSHOT,)).to_dict()
    edit(data["moments"][0])
    return data


@pytest.mark.parametrize("edit, message", [
    (lambda m: m["joints"].update(a_bot=[0.1, 0.2]),
     r"attempts\[1\]\.feedback\.moments\[0\]\.joints\.a_bot: expected a list of 6 finite numbers, got \[0\.1, 0\.2\]"),
    (lambda m: m["poses"]["plate"].pop(),
     r"attempts\[1\]\.feedback\.moments\[0\]\.poses\.plate: expected a 4 x 4 list of finite numbers"),
    (lambda m: m["poses"]["plate"][1].__setitem__(3, "-0.2"),
     r"moments\[0\]\.poses\.plate\[1\]\[3\]: expected a finite number, got '-0\.2'"),
    (lambda m: m["grippers"].update(a_bot=True), r"moments\[0\]\.grippers\.a_bot: expected a finite number, got True"),
    (lambda m: m["attachments"]["apple"].pop("robot"),
     r"moments\[0\]\.attachments\.apple: expected the fields 'robot' and 'tcp_T_object'"),
    (lambda m: m.update(colour="red"), r"moments\[0\]: unknown field 'colour' \(expected allowed, attachments"),
    (lambda m: m.pop("poses"), r"moments\[0\]: missing field 'poses'"),
    (lambda m: m["allowed"].append(["a", "b", "c"]), r"moments\[0\]\.allowed\[1\]: expected a list of one or two body names"),
    (lambda m: m.__setitem__("present", "apple"), r"moments\[0\]\.present: expected a list, got 'apple'"),
])
def test_a_malformed_snapshot_is_refused_saying_where_and_what_was_expected(edit, message):
    with pytest.raises(ValueError, match=message):
        Feedback.from_dict(_broken(edit), "attempts[1].feedback")


def test_a_failure_naming_a_moment_not_stored_is_refused():
    data = _feedback((SNAPSHOT,), moment=3).to_dict()
    with pytest.raises(ValueError, match=r"feedback\.failures\[0\]\.moment: expected the index of one of the 1 stored"):
        Feedback.from_dict(data)
    data = copy.deepcopy(data)
    data["failures"][0]["moment"] = "0"
    with pytest.raises(ValueError, match=r"feedback\.failures\[0\]\.moment: expected the index of a stored moment"):
        Feedback.from_dict(data)
    data = _feedback(None, moment=None).to_dict()
    data["failures"][0]["moment"] = 0
    with pytest.raises(ValueError, match="one of the 0 stored moments"):
        Feedback.from_dict(data)
