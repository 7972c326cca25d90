"""Episodes for the viewer tests: one real verified episode, and a copy with a failed attempt.

The verified episode is planned once per session (pick_and_place/01, about a second). The copy
gets, as attempt 1, the feedback of a collision at that plan's second step, with the arm
configuration and the colliding pair a motion stage stores, so the failed-stage list, the
snapshot pose and the highlighting have something definite to show.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

COLLISION_Q = [1.2, -1.9, 1.7, -1.4, -1.57, 0.3]
PAIR = ["a_bot_forearm_link", "table"]


@pytest.fixture(scope="session")
def episode_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A directory with episode.json and trajectories.json of a verified pick-and-place episode."""
    import vilain_tamp as vt

    directory = tmp_path_factory.mktemp("episode")
    record = vt.run_episode("pick_and_place/01", max_cp=0)
    assert record.success and record.plan_found
    record.write(directory / "episode.json")
    return directory


@pytest.fixture(scope="session")
def failed_episode_dir(episode_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The same episode with a second attempt that failed: a collision of a_bot at step 2."""
    directory = tmp_path_factory.mktemp("failed")
    for name in ("episode.json", "trajectories.json"):
        shutil.copy(episode_dir / name, directory / name)
    data = json.loads((directory / "episode.json").read_text())
    attempt = dict(data["attempts"][0], index=1, success=False, notes=[])
    failure = {"stage_path": ["plan", "place_2", "place_place_2", "compute ik"], "stage_type": "ComputeIK",
               "kind": "collision", "robot": "a_bot", "objects": ["apple", "plate"], "collisions": [PAIR],
               "comment": "Collision between 'a_bot_forearm_link' and 'table'", "details": {"q": COLLISION_Q}}
    attempt["feedback"] = {"source": "motion", "kind": "motion_failure", "summary": "", "trace": "",
                           "message": "Motion planning has failed.", "failures": [failure, dict(failure)],
                           "failed_step": 2, "failed_action": "place", "robot": "a_bot", "objects": ["apple", "plate"],
                           "reason": "collision", "collision": PAIR, "details": {}}
    data["attempts"].append(attempt)
    (directory / "episode.json").write_text(json.dumps(data))
    return directory


@pytest.fixture(scope="session")
def moment_episode_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real failed episode whose record stores its failure moments: pick_obstacle_dual/06 without
    corrective planning (a few seconds), whose third step, placing the held potato, has no IK."""
    import vilain_tamp as vt

    directory = tmp_path_factory.mktemp("moment")
    record = vt.run_episode("pick_obstacle_dual/06", max_cp=0)
    assert not record.plan_found and record.attempts[0].feedback is not None
    record.write(directory / "episode.json")
    return directory
