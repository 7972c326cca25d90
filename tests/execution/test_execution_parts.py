"""The parts of execution on their own: timing, segmentation, programmes, disturbances, the CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from vilain_tamp.errors import InputError
from vilain_tamp.execution.disturb import Disturbances, parse_disturbances
from vilain_tamp.execution.segmentation import SKILL, TRACKABLE, action_class, segment_plan
from vilain_tamp.execution.timing import UR5E_LIMITS, time_path
from vilain_tamp.execution.trajectory import action_programs
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.world.state import initial_state


def test_timed_pieces_stay_on_the_verified_segments_and_within_the_ur5e_limits():
    start = np.array([0.0, 0.0, 0.0, 0.0, 0.0, -5.0])
    path = [start, np.array([1.0, -0.5, 0.2, 0.0, 0.3, 5.0]), np.array([1.2, -0.5, 0.4, 0.1, 0.3, 5.0])]
    timed = time_path(path)
    assert timed.duration > 0
    peak = timed.peak_velocity()
    assert np.all(peak <= np.array(UR5E_LIMITS.velocity) + 1e-9)
    assert peak[5] == pytest.approx(math.pi, rel=0.02)  # 10 rad of wrist 3 reach its 180 deg/s
    for t in np.linspace(0.0, timed.duration, 97):
        q, _ = timed.sample(float(t))
        # on one of the two straight joint-space segments (phase synchronisation)
        on = []
        for a, b in zip(path, path[1:]):
            d = b - a
            s = float(np.clip(np.dot(q - a, d) / np.dot(d, d), 0, 1))
            on.append(float(np.linalg.norm(a + s * d - q)))
        assert min(on) < 1e-6
    assert np.allclose(timed.sample(timed.duration)[0], path[-1])
    # accelerating to pi rad/s at 1.4 rad/s^2 takes pi / 1.4 s, twice, plus the cruise
    assert timed.duration > 2 * math.pi / 1.4


def test_every_domain_action_has_one_execution_class_and_a_plan_segments_around_skills():
    assert {action_class(a.lower()) for a in load_domain().actions} == {TRACKABLE, SKILL}
    steps = [PlanStep(a, ()) for a in ("pick", "place", "fixture", "equip_tool", "slice", "clean_up", "serve_food")]
    segments = segment_plan(steps)
    assert [(s.kind, s.positions) for s in segments] == [(TRACKABLE, (1, 2, 3, 4)), (SKILL, (5,)), (TRACKABLE, (6, 7))]


def test_a_solution_becomes_one_programme_per_action(pick_place):
    result = pick_place.result
    world = pick_place.executor.cache.world(pick_place.scene)
    programs = action_programs(result.plan, result.trajectories, initial_state(world.model, pick_place.scene))
    assert [p.position for p in programs] == [1, 2]
    pick, place = programs
    assert [s.kind for s in pick.stages] == ["move", "move", "gripper", "move", "move"]
    grip = pick.stages[2]
    assert grip.opening == pytest.approx(0.073, abs=1e-3) and [e.kind for e in grip.events] == ["attach"]
    assert pick.expected_after.attached_to("apple") == "a_bot"
    assert place.expected_after.support_of("apple") == "plate"


def test_disturbances_are_read_with_their_units_and_bad_ones_are_named():
    d = parse_disturbances("pose_noise=0.005, slice_shift=0.03,grasp_slip=0.5,move=0.04,move_at=2,move_object=apple")
    assert d == Disturbances(pose_noise=0.005, slice_shift=0.03, grasp_slip=0.5, move=0.04, move_at=2, move_object="apple")
    assert parse_disturbances("") == Disturbances()
    for bad, said in (("wind=3", "unknown disturbance"), ("grasp_slip=2", "between"), ("move", "KIND=VALUE"),
                      ("move_at=0", "move_at"), ("pose_noise=x", "number")):
        with pytest.raises(InputError, match=said):
            parse_disturbances(bad)


def test_the_execute_command_plans_executes_and_writes_the_record(tmp_path, capsys):
    from vilain_tamp.cli import main

    out = tmp_path / "execution.json"
    code = main(["execute", "--task", "pick_and_place", "--problem", "1", "--disturb", "move=0.04", "--out", str(out)])
    printed = capsys.readouterr().out
    assert code == 0, printed
    assert "replan before step 1" in printed and "goal (At apple plate) holds on the physical end state" in printed
    data = json.loads(out.read_text())
    assert data["success"] and data["replans"][0]["success"] and data["disturbances"]["move"] == 0.04
    from vilain_tamp.contract.environment_probe import current_environment

    assert data["environment"] == current_environment().to_dict()


def test_run_execute_json_prints_the_execution_as_execution_json_holds_it(tmp_path, capsys):
    """`run --execute --json`: stdout is one JSON document whose "execution" is the document
    --out writes to execution.json (rounds; each execution's segments, replans, goal checks)."""
    from vilain_tamp.cli import main

    code = main(["run", "--task", "pick_and_place", "--problem", "1", "--max-cp", "0", "--execute", "--json",
                 "--disturb", "move=0.04", "--out", str(tmp_path)])
    printed = capsys.readouterr().out
    assert code == 0, printed
    data = json.loads(printed)
    assert data["success"] and data["plan"] == ["(pick a_bot apple tray)", "(place a_bot apple plate)"]
    assert data["execution"] == json.loads((tmp_path / "execution.json").read_text())
    (only,) = data["execution"]["rounds"]
    execution = only["execution"]
    assert execution["success"] and execution["plan"] == data["plan"] and "correction" not in only
    assert execution["segments"] and execution["replans"][0]["success"] and execution["effect_checks"]
    assert execution["goal"] == [{"goal": "(At apple plate)", "holds": True, "observed": "the apple is on plate"}]


def test_the_execute_command_refuses_bad_input_in_one_line(capsys):
    from vilain_tamp.cli import main

    assert main(["execute", "--task", "pick_and_place", "--problem", "1", "--disturb", "wind=3"]) == 2
    assert "unknown disturbance 'wind'" in capsys.readouterr().err
    assert main(["execute"]) == 2


def test_the_execute_command_runs_the_plan_of_an_episode_directory(tmp_path, capsys):
    from vilain_tamp.cli import main

    assert main(["run", "--task", "pick_and_place", "--problem", "1", "--max-cp", "0", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    assert main(["execute", str(tmp_path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["success"] and data["plan"] == ["(pick a_bot apple tray)", "(place a_bot apple plate)"]
    assert data["goal"][0]["holds"] is True
