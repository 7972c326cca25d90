"""A perceived pose is a typed record in a TAMP call's stats: it writes the keys episode.json has
always had (an attempt's `stats.perceived_poses`), reads back equal, and a malformed one is
refused with the key that is wrong."""

from __future__ import annotations

import json

import pytest

from vilain_tamp.contract import PerceivedPose, Stats

APPLE = PerceivedPose("apple", (0.123456, -0.2, 0.81234), "tray", 412, 0.0123456, "; 3 points dropped")

#: A stats object as episode.json has held it since perceived poses were written.
STORED = {"tp_attempts": 1, "mp_attempts": 1, "perceived_poses": [
    {"name": "apple", "xyz": [0.1235, -0.2, 0.8123], "support": "tray", "points": 412, "error_m": 0.0123,
     "note": "; 3 points dropped"}]}


def test_a_perceived_pose_writes_the_keys_it_always_had_rounded_to_a_tenth_of_a_millimetre():
    assert Stats(tp_attempts=1, mp_attempts=1, perceived_poses=(APPLE,)).to_dict(times=False) == STORED


def test_stats_with_perceived_poses_read_back_as_the_records_written():
    recorded = Stats(tp_attempts=1, mp_attempts=1, perceived_poses=(APPLE.as_recorded(),))
    again = Stats.from_dict(json.loads(json.dumps(recorded.to_dict())))
    assert again == recorded
    (pose,) = again.perceived_poses or ()
    assert (pose.name, pose.support, pose.points) == ("apple", "tray", 412)
    assert pose.xyz == (0.1235, -0.2, 0.8123) and pose.error_m == 0.0123


def test_a_stored_record_of_perceived_poses_loads():
    (pose,) = Stats.from_dict(STORED).perceived_poses or ()
    assert pose == APPLE.as_recorded() and pose.sentence() == "the apple was perceived at (0.123, -0.200) on tray"


@pytest.mark.parametrize(("change", "named"), [
    ({"xyz": [0.1, 0.2]}, r"stats\.perceived_poses\[0\]\.xyz: expected a list of 3 finite numbers"),
    ({"xyz": "0.1 0.2 0.8"}, r"stats\.perceived_poses\[0\]\.xyz"),
    ({"error_m": "small"}, r"stats\.perceived_poses\[0\]\.error_m: expected a distance in metres"),
    ({"error_m": -0.1}, r"\.error_m"),
    ({"points": 4.5}, r"\.points: expected a whole number"),
    ({"support": 3}, r"\.support: expected text"),
    ({"name": None}, r"\.name: expected text, got null"),
])
def test_a_malformed_perceived_pose_is_refused_naming_its_key(change, named):
    bad = {**STORED, "perceived_poses": [{**STORED["perceived_poses"][0], **change}]}
    with pytest.raises(ValueError, match=named):
        Stats.from_dict(bad)


def test_a_perceived_pose_missing_a_key_or_not_an_object_is_refused():
    pose = dict(STORED["perceived_poses"][0])
    del pose["support"]
    with pytest.raises(ValueError, match=r"perceived_poses\[0\]: missing support"):
        Stats.from_dict({"perceived_poses": [pose]})
    with pytest.raises(ValueError, match=r"perceived_poses\[0\]: expected an object"):
        Stats.from_dict({"perceived_poses": ["apple"]})
    with pytest.raises(ValueError, match=r"perceived_poses: expected a list of perceived poses"):
        Stats.from_dict({"perceived_poses": {"apple": {}}})
