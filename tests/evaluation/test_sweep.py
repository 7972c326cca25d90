"""Real sweeps through `vilain-tamp eval`: files written, resume after a kill, worker count, refusals.

Each sweep is pick_and_place with two problems and N_CP,max ∈ {0, 1} (four episodes, each in a
fresh worker process). Problem 8 needs one corrective round, so CP changes the numbers.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from tests.evaluation.conftest import run_eval, summary_without_times

SMALL = ("--tasks", "pick_and_place", "--max-cp", "0,1")
WITH_CP = (*SMALL, "--problems", "1,8")
FIGURES = ("success_by_task.png", "failure_modes.png", "success_vs_cp.png")


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The uninterrupted one-worker sweep of problems 1 and 8."""
    out = tmp_path_factory.mktemp("reference")
    from vilain_tamp.cli import main

    assert main(["eval", *WITH_CP, "--workers", "1", "--no-progress", "--out", str(out)]) == 0
    return out


def test_a_small_sweep_writes_results_episodes_summary_and_report(tmp_path: Path, capsys) -> None:
    code, out, err = run_eval(capsys, *SMALL, "--limit", "2", "--methods", "vilain-tamp,baseline",
                              "--workers", "1", "--out", str(tmp_path))
    assert code == 0
    assert err.strip().splitlines() == [
        "vilain-tamp eval: cannot run baseline with --interpreter rules: the baseline has a model write the plan: "
        "it needs --interpreter vilain and a model endpoint; running the others"]
    lines = [json.loads(text) for text in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert sorted((ln["problem"], ln["max_cp"]) for ln in lines) == [(1, 0), (1, 1), (2, 0), (2, 1)]
    assert {ln["method"] for ln in lines} == {"vilain-tamp"}
    for ln in lines:
        assert "scene" not in ln and ln["time"]["total_s"] > 0
        record = json.loads((tmp_path / ln["episode"]).read_text())
        assert record["task"] == "pick_and_place" and record["problem_id"] == ln["problem"]
        assert record["max_cp"] == ln["max_cp"] and record["success"] == ln["success"]
    summary = json.loads((tmp_path / "summary.json").read_text())
    tasks = [(row["task"], row["max_cp"]) for row in summary["rows"]]
    assert tasks == [("pick_and_place", 0), ("pick_and_place", 1), ("overall", 0), ("overall", 1)]
    row = summary["rows"][0]
    for name in ("n", "success_rate", "tp_mean", "mp_mean", "time_mean_s", "time_sd_s", "failure_modes",
                 "problem_quality"):
        assert name in row
    assert row["n"] == 2 and set(row["failure_modes"]) == {"nonexistent_object", "manipulation_planning",
                                                           "task_planning", "wrong_goal"}
    assert row["problem_quality"]["objects_f1"] == 1.0
    report = (tmp_path / "report.md").read_text()
    for png in FIGURES:
        assert f"]({png})" in report
        assert (tmp_path / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| Task | %SR | #TP | #MP | Mean s | SD s | n |" in report
    assert "ran 4 of 4 episodes" in out


def test_corrective_planning_shows_in_the_summary(reference: Path) -> None:
    rows = {(r["task"], r["max_cp"]): r for r in json.loads((reference / "summary.json").read_text())["rows"]}
    no_cp, cp = rows[("pick_and_place", 0)], rows[("pick_and_place", 1)]
    assert no_cp["success_rate"] == 0.5 and no_cp["failure_modes"]["manipulation_planning"] == 0.5
    assert cp["success_rate"] == 1.0 and cp["tp_mean"] == 1.5


def test_resume_after_a_kill_gives_the_uninterrupted_summary(reference: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "resumed"
    shutil.copytree(reference, out)
    results = out / "results.jsonl"
    results.write_text(results.read_text().splitlines()[0] + "\n")  # as if killed after the first episode
    for name in ("summary.json", "report.md"):
        (out / name).unlink()
    code, stdout, _ = run_eval(capsys, *WITH_CP, "--workers", "1", "--resume", "--out", str(out))
    assert code == 0 and "ran 3 of 4 episodes (1 already recorded)" in stdout
    assert len(results.read_text().splitlines()) == 4
    assert summary_without_times(out) == summary_without_times(reference)


def test_two_workers_give_the_same_summary_as_one(reference: Path, tmp_path: Path, capsys) -> None:
    code, _, _ = run_eval(capsys, *WITH_CP, "--workers", "2", "--out", str(tmp_path))
    assert code == 0
    assert summary_without_times(tmp_path) == summary_without_times(reference)


def test_a_corrupt_line_is_reported_and_skipped(reference: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "corrupt"
    shutil.copytree(reference, out)
    lines = (out / "results.jsonl").read_text().splitlines()
    (out / "results.jsonl").write_text("\n".join([lines[0], '{"task": "pick_and_pl', *lines[1:]]) + "\n")
    code, _, err = run_eval(capsys, "--out", str(out), "--report-only")
    assert code == 0
    assert err.strip().splitlines() == [f"vilain-tamp eval: {out / 'results.jsonl'} line 2: not valid JSON "
                                        "(Unterminated string starting at, column 10); skipped"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["skipped_lines"] == [2] and summary["episodes"] == 4
    assert summary_without_times(out)["rows"] == summary_without_times(reference)["rows"]
    code, stdout, _ = run_eval(capsys, *WITH_CP, "--resume", "--out", str(out))  # nothing left to run
    assert code == 0 and "ran 0 of 4 episodes (4 already recorded)" in stdout


def test_results_are_not_mixed_into_an_old_sweep_without_resume(reference: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "again"
    shutil.copytree(reference, out)
    code, _, err = run_eval(capsys, *WITH_CP, "--out", str(out))
    assert code == 2 and "already holds 4 episodes: add --resume" in err and len(err.strip().splitlines()) == 1
    code, _, err = run_eval(capsys, *WITH_CP, "--seed", "5", "--resume", "--out", str(out))
    assert code == 2 and "was run with seed 0, this sweep would use 5" in err


def test_the_baseline_with_the_rules_interpreter_is_refused_in_one_line(tmp_path: Path, capsys) -> None:
    code, out, err = run_eval(capsys, *SMALL, "--methods", "baseline", "--interpreter", "rules",
                              "--out", str(tmp_path / "x"))
    assert code == 2 and out == ""
    assert err.strip().splitlines() == [
        "vilain-tamp eval: error: cannot run baseline with --interpreter rules: the baseline has a model write the "
        "plan: it needs --interpreter vilain and a model endpoint"]
    assert not (tmp_path / "x").exists()


def test_a_model_interpreter_without_an_endpoint_is_refused_in_one_line(tmp_path: Path, capsys) -> None:
    code, _, err = run_eval(capsys, *SMALL, "--interpreter", "vilain", "--out", str(tmp_path))
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "cannot run vilain-tamp with --interpreter vilain: no model endpoint configured" in err


@pytest.mark.parametrize("args, message", [
    (("--tasks", "pick_and_plate"), "--tasks: no task 'pick_and_plate'"),
    (("--max-cp", "0,x"), "--max-cp: expected comma-separated whole numbers"),
    (("--icl", "-1"), "--icl: expected comma-separated whole numbers"),
    (("--samples", "0"), "--samples: expected a whole number of at least 1"),
    (("--workers", "two"), "--workers: expected a whole number of at least 1"),
    (("--methods", "llm+p"), "--methods: unknown value 'llm+p'"),
    (("--motion-time", "nan"), "--motion-time: expected a positive number of seconds"),
])
def test_bad_flags_are_one_error_line(tmp_path: Path, capsys, args: tuple[str, ...], message: str) -> None:
    code, out, err = run_eval(capsys, *args, "--out", str(tmp_path))
    errors = [text for text in err.splitlines() if "error" in text]
    assert code == 2 and len(errors) == 1 and message in errors[0]
    assert "Traceback" not in err and not (tmp_path / "results.jsonl").exists()


def test_report_only_needs_results(tmp_path: Path, capsys) -> None:
    code, _, err = run_eval(capsys, "--out", str(tmp_path), "--report-only")
    assert code == 2 and err.strip() == f"vilain-tamp eval: error: no results.jsonl in {tmp_path}: run the sweep first"

