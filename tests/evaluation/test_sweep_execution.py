"""`eval --execute`: verified plans executed in physics after planning, in both modes and every
disturbance setting, with execution success, replans and times in results.jsonl, summary.json and
the report; the flags read strictly; old lines without executions still read; resume keeps to
the execution settings it started with.

The real sweep is one episode, slice_and_serve/02 (N_CP,max = 0, seed 2): the slices pushed 10 cm
across their row lie clear of the open fingers, so open-loop execution closes on air and fails
on the serving's effects, and adaptive execution replans the serving and succeeds
(tests/execution/test_execution_tasks.py measures the margins of the same push).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tests.evaluation.conftest import line, run_eval, write_lines
from vilain_tamp.errors import InputError
from vilain_tamp.evaluation import read_results, summarize
from vilain_tamp.evaluation.execution_sweep import DisturbSetting, parse_disturb_sweep, parse_modes

SWEEP = ("--tasks", "slice_and_serve", "--problems", "2", "--max-cp", "0", "--seed", "2", "--workers", "1", "--execute")


def test_disturb_sizes_make_one_setting_each_and_bad_flags_are_named() -> None:
    assert parse_disturb_sweep("slice-displacement=0,0.02,0.04") == (
        DisturbSetting("none", "slice_shift", 0.0), DisturbSetting("slice_shift=0.02", "slice_shift", 0.02),
        DisturbSetting("slice_shift=0.04", "slice_shift", 0.04))
    assert parse_disturb_sweep("obs_noise=0.001,slice_shift=0.01,0.03") == (
        DisturbSetting("obs_noise=0.001,slice_shift=0.01", "slice_shift", 0.01),
        DisturbSetting("obs_noise=0.001,slice_shift=0.03", "slice_shift", 0.03))
    assert parse_disturb_sweep(None) == (DisturbSetting("none", None, 0.0),)
    assert parse_disturb_sweep("move=0.03,move_at=2") == (DisturbSetting("move=0.03,move_at=2", "move", 0.03),)
    assert parse_modes("open-loop,adaptive") == ("adaptive", "open-loop") and parse_modes("open_loop") == ("open-loop",)
    for bad, said in (("0.04", "expected KIND=VALUE"), ("slice_shift=0,0.04,move=0.1,0.2", "only one kind"),
                      ("slice_shift=0.04,0.04", "listed twice"), ("slice_shift=1", "between"),
                      ("wind=3", "unknown disturbance")):
        with pytest.raises(InputError, match=said):
            parse_disturb_sweep(bad)
    with pytest.raises(InputError, match="unknown mode 'closed'"):
        parse_modes("adaptive,closed")


def _run(mode: str, disturb: str, size: float, success: bool, replans: int = 0) -> dict:
    failure = None if success else {"reason": "effect_violated", "action": "(serve_food ...)", "position": 7,
                                    "expected": "(Served cucumber bowl)", "observed": "on the board"}
    return {"mode": mode, "disturb": disturb, "kind": "slice_shift", "size": size, "success": success,
            "goal_reached": success, "replans": replans, "replans_failed": 0, "stopped_at": None if success else 7,
            "failure": failure, "sim_time_s": 70.0, "wall_time_s": 5.0, "error": None}


def _executed(problem: int, runs: list[dict], plan_found: bool = True) -> dict:
    data = line("slice_and_serve", problem, success=plan_found)
    data["execution"] = {"modes": ["adaptive", "open-loop"], "disturb": ["none", "slice_shift=0.04"],
                         "runs": runs if plan_found else [], "records": None}
    return data


def test_execution_rows_count_rates_over_executed_and_all_trials_and_the_recoveries(tmp_path: Path) -> None:
    lines = [
        _executed(1, [_run("adaptive", "none", 0.0, True), _run("open-loop", "none", 0.0, True),
                      _run("adaptive", "slice_shift=0.04", 0.04, True, 1), _run("open-loop", "slice_shift=0.04", 0.04, False)]),
        _executed(2, [_run("adaptive", "none", 0.0, True), _run("open-loop", "none", 0.0, True),
                      _run("adaptive", "slice_shift=0.04", 0.04, True, 1), _run("open-loop", "slice_shift=0.04", 0.04, True)]),
        _executed(3, [], plan_found=False),
    ]
    results = read_results(write_lines(tmp_path / "results.jsonl", lines))
    assert not results.skipped and results.lines[0].execution["runs"][0]["mode"] == "adaptive"
    assert results.lines[0].to_dict()["execution"] == lines[0]["execution"]  # round trip
    rows = {(r.task, r.mode, r.disturb): r for r in summarize(results.lines).execution}
    adaptive, open_loop = rows[("overall", "adaptive", "slice_shift=0.04")], rows[("overall", "open-loop", "slice_shift=0.04")]
    assert (adaptive.n, adaptive.executed, adaptive.successes) == (3, 2, 2)
    assert adaptive.success_rate == 1.0 and adaptive.success_rate_all == round(2 / 3, 6)
    assert (adaptive.open_loop_failures, adaptive.recovered, adaptive.replans_mean) == (1, 1, 1.0)
    assert open_loop.success_rate == 0.5 and open_loop.failure_reasons == {"effect_violated": 1}
    assert open_loop.recovered is None and "recovered" not in open_loop.to_dict()
    assert rows[("overall", "adaptive", "none")].size == 0.0 and adaptive.size == 0.04


def test_lines_without_executions_still_read_and_give_no_execution_rows(tmp_path: Path) -> None:
    results = read_results(write_lines(tmp_path / "results.jsonl", [line(problem=1), line(problem=2)]))
    assert not results.skipped and results.lines[0].execution is None
    assert "execution" not in results.lines[0].to_dict()
    summary = summarize(results.lines)
    assert summary.execution == [] and "execution" not in summary.to_dict()
    broken = dict(line(problem=3), execution={"runs": [{"mode": "adaptive"}], "modes": [], "disturb": []})
    assert read_results(write_lines(tmp_path / "broken.jsonl", [broken])).skipped


@pytest.fixture(scope="module")
def executed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One --execute sweep of slice_and_serve/02 with the slices pushed 10 cm."""
    out = tmp_path_factory.mktemp("executed")
    from vilain_tamp.cli import main

    assert main(["eval", *SWEEP, "--disturb", "slice-displacement=0.1", "--no-progress", "--out", str(out)]) == 0
    return out


def test_an_execute_sweep_records_both_modes_and_reports_them(executed: Path) -> None:
    (data,) = [json.loads(text) for text in (executed / "results.jsonl").read_text().splitlines()]
    assert data["plan_found"] and data["execution"]["modes"] == ["adaptive", "open-loop"]
    assert data["execution"]["disturb"] == ["slice_shift=0.1"]
    runs = {run["mode"]: run for run in data["execution"]["runs"]}
    assert runs["adaptive"]["success"] and runs["adaptive"]["replans"] >= 1 and runs["adaptive"]["goal_reached"]
    assert not runs["open-loop"]["success"] and runs["open-loop"]["stopped_at"] == 7
    assert runs["open-loop"]["failure"] == {"reason": "effect_violated", "position": 7,
                                            "action": "(serve_food a_bot carrot cutting_board plate)",
                                            "expected": "(Served carrot plate)",
                                            "observed": "the carrot's slices are on cutting_board"}
    assert all(run["sim_time_s"] > 10 and run["wall_time_s"] > 0 and run["error"] is None for run in runs.values())
    # the record names its trajectories, and the full execution records sit beside it
    record = json.loads((executed / data["episode"]).read_text())
    trajectories = json.loads((executed / "episodes" / record["trajectories_file"]).read_text())
    assert trajectories["plan"] == record["plan"]
    full = json.loads((executed / data["execution"]["records"]).read_text())["executions"]
    assert [(r["mode"], r["success"]) for r in full] == [("adaptive", True), ("open-loop", False)]
    assert full[0]["replans"] and full[0]["observations"]
    # the cause of the open-loop failure: the serving grasp closed on air, the slices 10 cm off
    serving = [g for g in full[1]["grasps"] if g["name"] == "carrot_slices"]
    assert [(g["left_touch"], g["right_touch"], g["assist"]) for g in serving] == [(False, False, False)]
    (deviation,) = full[0]["replans"][0]["deviations"]
    assert deviation["name"] == "carrot_slices" and 0.095 < deviation["distance_m"] < 0.105
    summary = json.loads((executed / "summary.json").read_text())
    rows = {(r["task"], r["mode"]): r for r in summary["execution"]}
    assert rows[("overall", "adaptive")]["success_rate"] == 1.0 and rows[("overall", "open-loop")]["success_rate"] == 0.0
    assert rows[("overall", "adaptive")]["recovered"] == rows[("overall", "adaptive")]["open_loop_failures"] == 1
    report = (executed / "report.md").read_text()
    assert "## Execution in physics" in report and "](execution_vs_disturbance.png)" in report
    assert "| Slice and Serve | ViLaIn-TAMP (rules, true state), No-CP | adaptive | slice_shift=0.1 | 1/1 | 100.0 |" in report
    assert (executed / "execution_vs_disturbance.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_resume_keeps_to_the_execution_settings_of_the_sweep(executed: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "resumed"
    shutil.copytree(executed, out)
    code, stdout, _ = run_eval(capsys, *SWEEP, "--disturb", "slice_shift=0.1", "--resume", "--out", str(out))
    assert code == 0 and "ran 0 of 1 episodes (1 already recorded)" in stdout
    assert "execution adaptive" in stdout and "recovered 1/1" in stdout
    code, _, err = run_eval(capsys, *SWEEP, "--disturb", "slice_shift=0.02", "--resume", "--out", str(out))
    assert code == 2 and "other execution settings" in err and len(err.strip().splitlines()) == 1
    code, _, err = run_eval(capsys, *SWEEP[:-1], "--resume", "--out", str(out))  # no --execute
    assert code == 2 and "no --execute" in err


@pytest.mark.parametrize(("args", "message"), [
    (("--disturb", "slice_shift=0.04"), "--disturb and --execution-modes need --execute"),
    (("--execute", "--execution-modes", "closed"), "unknown mode 'closed'"),
    (("--execute", "--disturb", "slice_shift=0,0.04,move=0.1,0.2"), "only one kind may list several sizes"),
])
def test_bad_execution_flags_are_one_error_line(tmp_path: Path, capsys, args: tuple[str, ...], message: str) -> None:
    code, _, err = run_eval(capsys, "--tasks", "pick_and_place", "--limit", "1", *args, "--out", str(tmp_path / "x"))
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
