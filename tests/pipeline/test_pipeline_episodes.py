"""Algorithm 1 end to end with the rules interpreter: corrections, records, replay, CLI errors."""

import json
import subprocess
import sys

import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.cli import main
from vilain_tamp.pipeline.episode import EpisodeRecord
from vilain_tamp.pipeline.methods import MethodSettings, run_with


def _spec(task, number):
    p = load_problem(task, number)
    return p.episode_spec()


@pytest.fixture(scope="module")
def corrected():
    return run_with(MethodSettings(), _spec("slice_and_serve", 6), max_cp=3, seed=0)


def test_corrective_planning_learns_the_reachability_it_lacked(corrected):
    assert corrected.success and corrected.goal_reached_on_ground_truth
    assert len(corrected.attempts) >= 2 and corrected.tp_attempts == len(corrected.attempts)
    first = corrected.attempts[0]
    assert not first.success and first.feedback.source == "motion"
    assert "CanNotReach" not in first.problem_text
    revised = corrected.attempts[1]
    assert "(CanNotReach" in revised.problem_text and any("added (CanNotReach" in n for n in revised.notes)
    assert any(s.startswith("(equip_tool b_bot") for s in corrected.plan)
    assert corrected.problem_quality["init"]["precision"] == 1.0
    assert corrected.failure_mode is None


def test_without_corrective_planning_the_trap_is_a_failure():
    record = run_with(MethodSettings(), _spec("slice_and_serve", 6), max_cp=0, seed=0)
    assert not record.success and len(record.attempts) == 1
    assert record.failure_mode == "manipulation_planning"


def test_record_round_trips_and_replays_to_the_same_plan(corrected, tmp_path):
    path = corrected.write(tmp_path / "episode.json")
    again = EpisodeRecord.read(path)
    assert again.to_dict() == json.loads(path.read_text())
    replay = run_with(MethodSettings(), _spec("slice_and_serve", 6), max_cp=again.max_cp, seed=again.seed)
    assert replay.plan == again.plan
    assert [a.problem_text for a in replay.attempts] == [a.problem_text for a in again.attempts]
    assert [a.feedback.message if a.feedback else None for a in replay.attempts] == \
        [a.feedback.message if a.feedback else None for a in again.attempts]


def test_run_on_a_hand_written_scene(tmp_path, capsys):
    scene = load_problem("pick_and_place", 1).scene_path.read_text()
    data = json.loads(scene)
    data["name"] = "my_kitchen"
    data["items"][0]["name"] = "tomato"
    data["items"][0]["shape"] = "ellipsoid"
    data["items"][0]["size"] = [0.066, 0.066, 0.056]
    data["items"][0]["pose"]["xyz"][2] = 0.78 + 0.028 + 0.0005
    path = tmp_path / "my_kitchen.json"
    path.write_text(json.dumps(data))
    code = main(["run", "--scene", str(path), "--instruction", "Put the tomato in the bowl.", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"]
    assert out["plan"][-1].startswith("(place") and out["plan"][-1].endswith("tomato bowl)")
    assert out["goal_reached_on_ground_truth"] is None
    from vilain_tamp.contract.environment_probe import current_environment

    assert out["environment"] == current_environment().to_dict()  # run --json names its environment
    assert "execution" not in out  # only `run --execute --json` reports an execution


@pytest.mark.parametrize("args, expected", [
    (["run", "--task", "cooking", "--problem", "1"], "no task 'cooking'"),
    (["run", "--task", "pick_and_place", "--problem", "99"], "no problem 99"),
    (["run", "--task", "pick_and_place", "--problem", "1", "--instruction", "juggle the apple"], "juggle"),
    (["run", "--scene", "slice_serve_cucumber", "--instruction", "Put the mango on the plate."], "mango"),
    (["run", "--method", "baseline", "--task", "pick_and_place", "--problem", "1"], "baseline"),
])
def test_bad_input_is_one_line_and_exit_2(args, expected, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expected in err[0] and "Traceback" not in err[0]


def test_malformed_scene_file_from_the_console(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": 1, "name": "x", "items": [{"name": "apple", "size": [0.1, -1]}]}')
    done = subprocess.run([sys.executable, "-m", "vilain_tamp", "run", "--scene", str(bad), "--instruction", "Slice the apple."],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and len(done.stderr.strip().splitlines()) == 1
