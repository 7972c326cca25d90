"""`vilain-tamp dataset import`, then `dataset list`, `run` and `eval` on what it wrote, as a user runs them.

Real components throughout: the import renders boxes with the project's camera, `run` plans with
Fast Downward and the motion level (rules interpreter, offline), `eval` runs its episode in a
worker process.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from vilain_tamp.cli import main

os.environ.setdefault("MUJOCO_GL", "egl")
FIXTURE = Path(__file__).resolve().parents[2] / "fixtures" / "vilain_dataset"


@pytest.fixture(autouse=True)
def _no_endpoints(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture(scope="module")
def benchmark(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("cli") / "bench"
    import io
    from contextlib import redirect_stdout

    printed = io.StringIO()
    with redirect_stdout(printed):
        assert main(["dataset", "import", str(FIXTURE), "--out", str(out), "--json"]) == 0
    return out, json.loads(printed.getvalue())


def test_import_writes_the_layout_and_the_report(benchmark):
    out, printed = benchmark
    assert json.loads((out / "import_report.json").read_text()) == printed
    assert (printed["imported"], printed["skipped"]) == (8, 4)
    for entry in printed["problems"]:
        directory = out / entry["id"]
        names = {p.name for p in directory.iterdir()}
        assert {"boxes.json", "instruction.json", "problem.pddl", "scene.json"} <= names
        assert names - {"boxes.json", "instruction.json", "problem.pddl", "scene.json"} <= {"observation.png", "recorded_failures"}
        labels = [label for label, _ in json.loads((directory / "boxes.json").read_text())]
        assert {"a_bot", "b_bot", "tray", "knife"} <= set(labels)
        assert all(w["kind"] == "no_photo" for w in entry["warnings"]), entry["warnings"]
    photo = out / "pick_and_place" / "01" / "observation.png"
    assert photo.read_bytes() == (FIXTURE / "moving" / "observations" / "problem1.png").read_bytes()
    assert {e["food"] for e in printed["size_estimates"]} >= {"apple", "cucumber", "lemon", "carrot", "tomato"}


def test_the_printed_summary_names_changes_and_skips(tmp_path: Path, capsys):
    assert main(["dataset", "import", str(FIXTURE / "slicing"), "--out", str(tmp_path / "one")]) == 0
    out = capsys.readouterr().out
    assert "problems/problem1.pddl -> slice_and_serve/01 (" in out  # the folder itself is a task folder
    assert "cannot_reach: (CanNotReach a_bot knife) -> (removed)" in out
    assert "type_fact: (PhysicalObject cucumber) -> cucumber - food" in out
    assert "problems/problem2.pddl: skipped" in out and "unknown_food" in out
    assert "; imported 1 problems, skipped 2" in out
    assert main(["dataset", "import", str(FIXTURE / "object_collision-dual"), "--out", str(tmp_path / "two"), "--brief"]) == 0
    out = capsys.readouterr().out
    assert "sizes from the authors' boxes" in out
    assert "pick_obstacle_dual/01: cucumber: box [411, 524, 483, 672] px -> length 0.25" in out  # 0.252 m projected
    assert "recorded failure recorded_failures/01.pddl <- failure_problems/problem1.pddl: lacks (isNotFree plate)" in out


def test_bad_paths_exit_2_in_one_line_and_nothing_importable_exits_1(benchmark, tmp_path: Path, capsys):
    out, _ = benchmark
    assert main(["dataset", "import", str(tmp_path / "missing"), "--out", str(tmp_path / "x")]) == 2
    assert capsys.readouterr().err.strip() == f"vilain-tamp dataset: error: {tmp_path / 'missing'}: no such directory"
    assert main(["dataset", "import", str(FIXTURE), "--out", str(out)]) == 2
    assert "is not empty" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert main(["dataset", "import", str(tmp_path / "empty"), "--out", str(tmp_path / "x")]) == 1
    assert "nothing could be imported" in capsys.readouterr().out and not (tmp_path / "x").exists()


def test_dataset_list_and_show_read_the_import(benchmark, capsys):
    out, _ = benchmark
    assert main(["dataset", "list", "--benchmark", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1] == "; 8 problems"
    assert any("pick_obstacle_single" in ln and "[a_bot only]" in ln and "success problems" in ln
               and "[1 recorded failure]" in ln for ln in lines)
    assert any(ln.startswith("reachability") for ln in lines)
    assert main(["dataset", "show", "pick_obstacle_dual", "1", "--benchmark", str(out), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["observation"] == str(out / "pick_obstacle_dual" / "01" / "observation.png")
    (failure,) = data["recorded_failures"]
    assert failure["problem"] == str(out / "pick_obstacle_dual" / "01" / "recorded_failures" / "01.pddl")
    assert failure["lacks"] == ["(isNotFree plate)"] and failure["adds"] == ["(CanNotReach a_bot lemon plate)"]
    assert main(["dataset", "show", "reachability", "1", "--benchmark", str(out)]) == 0
    shown = capsys.readouterr().out
    assert f"observation: {out / 'reachability' / '01' / 'observation.png'}" in shown
    assert "recorded failure 1: " in shown and "(from reachability/failure_problems/problem1.pddl)" in shown
    assert "lacks: (CanNotReach a_bot knife knife_holder), (CanNotReach b_bot carrot tray); adds: nothing" in shown
    assert main(["dataset", "show", "pick_obstacle_single", "2", "--benchmark", str(out)]) == 2
    assert "task 'pick_obstacle_single' has no problem 2" in capsys.readouterr().err
    assert main(["dataset", "show", "reachability", "1"]) == 2  # the packaged benchmark has no such task
    assert "task 'reachability' has no problems" in capsys.readouterr().err


def test_run_solves_an_imported_problem_end_to_end(benchmark, capsys):
    out, _ = benchmark
    assert main(["run", "--benchmark", str(out), "--task", "pick_and_place", "--problem", "1", "--max-cp", "0", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["success"] and result["goal_reached_on_ground_truth"]
    assert result["plan"] == ["(pick a_bot apple tray)", "(place a_bot apple plate)"]
    scene = out / "pick_and_place" / "01" / "scene.json"
    assert main(["run", "--scene", str(scene), "--instruction", "Put the apple on the plate.", "--max-cp", "0"]) == 0
    assert "success: yes" in capsys.readouterr().out


def test_eval_sweeps_the_imported_benchmark(benchmark, tmp_path: Path, capsys):
    out, _ = benchmark
    code = main(["eval", "--benchmark", str(out), "--tasks", "pick_and_place", "--problems", "1", "--interpreter", "rules",
                 "--max-cp", "0", "--workers", "1", "--no-progress", "--out", str(tmp_path / "sweep")])
    assert code == 0, capsys.readouterr().err
    (line,) = [json.loads(text) for text in (tmp_path / "sweep" / "results.jsonl").read_text().splitlines()]
    assert (line["task"], line["problem"], line["success"]) == ("pick_and_place", 1, True)
    summary = json.loads((tmp_path / "sweep" / "summary.json").read_text())
    assert summary["rows"][0]["problem_quality"]["objects_f1"] == 1.0
    code = main(["eval", "--benchmark", str(out), "--tasks", "slice_food", "--problems", "9", "--max-cp", "0",
                 "--no-progress", "--out", str(tmp_path / "none")])
    assert code == 2 and "task 'slice_food' has no problem 9 (problems: 1, 2)" in capsys.readouterr().err


def test_eval_sweeps_a_task_the_packaged_benchmark_lacks(benchmark, tmp_path: Path, capsys):
    out, _ = benchmark
    code = main(["eval", "--benchmark", str(out), "--tasks", "reachability", "--interpreter", "rules", "--max-cp", "0",
                 "--workers", "1", "--no-progress", "--out", str(tmp_path / "reach")])
    assert code == 0, capsys.readouterr().err
    (line,) = [json.loads(text) for text in (tmp_path / "reach" / "results.jsonl").read_text().splitlines()]
    assert (line["task"], line["problem"]) == ("reachability", 1)
    summary = json.loads((tmp_path / "reach" / "summary.json").read_text())
    assert {row["task"] for row in summary["rows"]} >= {"reachability"}
    assert "Reachability" in (tmp_path / "reach" / "report.md").read_text()
