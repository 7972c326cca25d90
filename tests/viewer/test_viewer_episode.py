"""What the viewer shows of a stored episode, checked without a browser: shapes, frames, failures.

The frames are the stored trajectories replayed through MuJoCo's kinematics, so the apple that
the plan carries to the plate must end on the plate and every drawn body must be where the
model puts it; the failed stages come from the record's feedback with their comments, pairs and
stored configuration; the panel's controls move the scene's body frames to the frames' poses.
"""

from __future__ import annotations

import socket
from pathlib import Path

import numpy as np
import pytest

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.episode import Attempt
from vilain_tamp.viewer.episode import load_episode
from vilain_tamp.viewer.failures import failed_stages
from vilain_tamp.viewer.geometry import body_shapes, capsule_mesh
from vilain_tamp.viewer.server import EpisodeServer, is_loopback

COLLISION_Q = [1.2, -1.9, 1.7, -1.4, -1.57, 0.3]  # what conftest.py's failed attempt stores
PAIR = ["a_bot_forearm_link", "table"]


def test_the_frames_replay_the_plan_and_carry_the_apple_to_the_plate(episode_dir: Path) -> None:
    episode = load_episode(episode_dir)
    timeline = episode.timeline
    assert [a.text for a in timeline.actions] == ["(pick a_bot apple tray)", "(place a_bot apple plate)"]
    assert timeline.frames > 20 and timeline.positions.shape == (timeline.frames, len(episode.shapes), 3)
    assert load_episode(episode_dir / "episode.json").timeline.frames == timeline.frames  # the record file too
    first, second = timeline.actions
    assert 0 < first.first <= first.last < second.first <= second.last == timeline.frames - 1
    assert all(timeline.action_at(s.first) == s.action for s in timeline.stages)
    apple = episode.body_index("apple")
    plate = np.array(next(loc for loc in episode.model.scene.locations if loc.name == "plate").centre)
    start, end = timeline.positions[0, apple], timeline.positions[-1, apple]
    assert np.linalg.norm(end[:2] - plate[:2]) < 0.05 < np.linalg.norm(start[:2] - plate[:2])
    # between two frames no joint moves more than the step: the arm glides, it does not jump
    moved = np.abs(np.diff(timeline.positions[:, episode.body_index("a_bot_wrist_3_link")], axis=0)).max()
    assert moved < 0.05


def test_every_geom_of_the_model_is_drawn_in_its_body(episode_dir: Path) -> None:
    episode = load_episode(episode_dir)
    mj = episode.model.mj
    drawn = sum(len(shape.geoms) for shape in body_shapes(mj))
    planes = sum(int(t) == 0 for t in mj.geom_type)  # mjGEOM_PLANE: the floor, drawn as the grid
    assert drawn == mj.ngeom - planes
    kinds = {geom.kind for shape in episode.shapes for geom in shape.geoms}
    assert {"box", "cylinder", "capsule"} <= kinds
    vertices, faces = capsule_mesh(0.05, 0.2)
    assert np.allclose(vertices.min(axis=0), (-0.05, -0.05, -0.25), atol=1e-6)
    assert np.allclose(vertices.max(axis=0), (0.05, 0.05, 0.25), atol=1e-6)
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    normals = np.cross(b - a, c - a)
    real = np.linalg.norm(normals, axis=1) > 1e-12
    assert np.all(np.einsum("ij,ij->i", normals, (a + b + c) / 3)[real] > 0)  # wound outwards


def test_failed_stages_are_listed_once_with_comment_pair_and_configuration(failed_episode_dir: Path) -> None:
    episode = load_episode(failed_episode_dir)
    assert len(episode.failures) == 1  # the same failure twice is one entry
    failure = episode.failures[0]
    assert (failure.attempt, failure.step, failure.action, failure.kind) == (1, 2, "place", "collision")
    assert failure.repeats == 2 and failure.collisions == (tuple(PAIR),)
    assert failure.joints == {"a_bot": tuple(COLLISION_Q)}
    assert "attempt 1 · step 2 place · compute ik: Collision" in failure.label()
    poses, where, targets = episode.snapshot(failure)
    assert "configuration the failure stored" in where and targets == ()
    writer_pose = poses.positions[episode.body_index("a_bot_wrist_3_link")]
    assert not np.allclose(writer_pose, episode.timeline.positions[0, episode.body_index("a_bot_wrist_3_link")])


def test_feedback_without_stage_failures_is_one_entry_of_its_attempt() -> None:
    feedback = Feedback("task_planner", "unsolvable", "", "", "The task planner found no plan.\nmore")
    attempts = [Attempt(0, "", [], False, feedback), Attempt(1, "", [], False, None)]
    listed, left_out = failed_stages(attempts)
    assert left_out == 0 and [(f.attempt, f.stage, f.comment) for f in listed] == [
        (0, "(task_planner)", "The task planner found no plan.")]


def test_what_is_not_an_episode_is_one_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no episode.json"):
        load_episode(tmp_path)
    (tmp_path / "episode.json").write_text("{}")
    with pytest.raises(InputError, match="not an episode record"):
        load_episode(tmp_path)


def test_loopback_addresses() -> None:
    assert all(is_loopback(h) for h in ("127.0.0.1", "127.1.2.3", "::1", "localhost"))
    assert not any(is_loopback(h) for h in ("0.0.0.0", "::", "192.168.1.4", "example.org"))


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_the_panel_moves_the_scene_along_the_timeline_and_shows_a_failure(failed_episode_dir: Path) -> None:
    episode = load_episode(failed_episode_dir)
    server = EpisodeServer(episode, port=_free_port(), playback_thread=False).start()  # the test ticks
    try:
        controls = server.controls
        assert controls is not None
        wrist = episode.body_index("a_bot_wrist_3_link")
        frame = controls.scene.frames[wrist]
        last = episode.timeline.frames - 1
        controls.frame.value = last  # as if the slider were dragged
        assert np.allclose(frame.position, episode.timeline.positions[last, wrist], atol=1e-6)
        assert controls.action.value.startswith("2. (place")
        controls.action.value = controls.action_labels[0]  # jump to the first action
        assert controls.frame.value == episode.timeline.actions[0].first
        controls.toggle()
        before = controls.frame.value
        for _ in range(3):
            controls.tick()
        assert controls.playing and controls.frame.value == before + 3
        painted = controls.show_failure(0)
        assert not controls.playing and painted == PAIR
        assert "forearm" in controls.failure_text.content and "Attempt 1" in controls.failure_text.content
        poses, _, _ = episode.snapshot(episode.failures[0])
        assert np.allclose(frame.position, poses.positions[wrist], atol=1e-6)
        controls.show_plan()
        assert controls.failure.value.startswith("(pick")
        assert np.allclose(frame.position, episode.timeline.positions[controls.frame.value, wrist], atol=1e-6)
    finally:
        server.stop()


def test_a_failed_stage_is_shown_in_the_stored_moment_without_planning(moment_episode_dir: Path) -> None:
    from vilain_tamp.motion.planning import searches_started
    from vilain_tamp.world.state import WorldState

    before = searches_started()
    episode = load_episode(moment_episode_dir)
    stored = [f for f in episode.failures if f.moment is not None]
    assert stored and all(f.step == 3 for f in stored)
    failure = stored[0]
    poses, where, _ = episode.snapshot(failure)
    assert searches_started() == before  # read, not planned again
    assert "the world this stage started from (stored with the record)" in where
    moment = episode.record.attempts[0].feedback.moments[failure.moment]
    world = WorldState.from_snapshot(moment, episode.model)
    assert world.attached_to("potato") is not None and episode.start.attached_to("potato") is None
    potato = episode.body_index("potato")
    assert not np.allclose(poses.positions[potato], episode.timeline.positions[0, potato])  # held, lifted off the tray


def test_a_record_before_stored_moments_says_so(failed_episode_dir: Path) -> None:
    episode = load_episode(failed_episode_dir)
    _, where, _ = episode.snapshot(episode.failures[0])
    assert "this record predates stored failure moments" in where and "before step 2" in where


def test_a_stored_moment_of_another_kitchen_is_one_input_error(moment_episode_dir: Path, tmp_path: Path) -> None:
    import json

    record = json.loads((moment_episode_dir / "episode.json").read_text())
    record["attempts"][0]["feedback"]["moments"][0]["poses"]["pumpkin"] = [[1.0, 0, 0, 0], [0, 1.0, 0, 0],
                                                                           [0, 0, 1.0, 0], [0, 0, 0, 1.0]]
    (tmp_path / "episode.json").write_text(json.dumps(record))
    with pytest.raises(InputError, match=r"attempt 0: feedback\.moments\[0\]: 'pumpkin' is not a movable object"):
        load_episode(tmp_path)
