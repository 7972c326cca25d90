"""Summary rows from hand-made results.jsonl lines: exact means, sample SD, rates, pooled rows."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from tests.evaluation.conftest import line, write_lines
from vilain_tamp.evaluation.outputs import rebuild
from vilain_tamp.evaluation.results_file import read_results
from vilain_tamp.evaluation.summary import summarize


def quality(objects_f1: float, init_f1: float, goal_f1: float, solves: bool | None) -> dict:
    part = lambda f1: {"precision": 1.0, "recall": f1, "f1": f1}  # noqa: E731
    return {"objects": part(objects_f1), "init": part(init_f1), "goal": part(goal_f1), "exact": False,
            "plan_solves_ground_truth": solves}


LINES = [
    # pick_and_place, No-CP: three trials
    line("pick_and_place", 1, success=True, tp=1, mp=1, total_s=1.0, quality=quality(1.0, 0.9, 1.0, True)),
    line("pick_and_place", 2, success=False, failure_mode="manipulation_planning", tp=2, mp=1, total_s=2.0,
         quality=quality(1.0, 0.6, 1.0, None)),
    line("pick_and_place", 3, success=False, plan_found=True, failure_mode="wrong_goal", tp=3, mp=2, total_s=4.0,
         quality=quality(0.5, 0.3, 0.0, False)),
    # slice_food, No-CP: two trials, one ended by a model error
    line("slice_food", 1, success=True, tp=1, mp=1, total_s=3.0,
         usage={"calls": 3, "cached_calls": 1, "failed_calls": 0, "prompt_tokens": 100, "completion_tokens": 10,
                "latency_s": 0.5}),
    line("slice_food", 2, success=False, failure_mode="task_planning", tp=0, mp=0, total_s=5.0, error="model down",
         usage={"calls": 1, "cached_calls": 0, "failed_calls": 1, "prompt_tokens": 0, "completion_tokens": 0,
                "latency_s": 0.25}),
    # pick_and_place with CP: one trial
    line("pick_and_place", 1, max_cp=3, success=True, tp=2, mp=2, total_s=6.0),
]


@pytest.fixture
def rows(tmp_path: Path) -> dict:
    path = write_lines(tmp_path / "results.jsonl", list(reversed(LINES)))  # file order must not matter
    summary = summarize(read_results(path).lines)
    return {(r.task, r.max_cp): r for r in summary.rows}


def test_a_task_row_has_exact_means_sample_sd_and_rates(rows: dict) -> None:
    row = rows[("pick_and_place", 0)]
    assert row.n == 3
    assert (row.success_rate, row.plan_found_rate) == (pytest.approx(1 / 3, abs=1e-6), pytest.approx(2 / 3, abs=1e-6))
    assert row.tp_mean == 2.0 and row.mp_mean == pytest.approx(4 / 3, abs=1e-6)
    assert row.time_mean_s == pytest.approx(7 / 3, abs=1e-6)
    assert row.time_sd_s == pytest.approx(math.sqrt(7 / 3), abs=1e-6)  # sample SD of 1, 2, 4
    assert row.failure_modes == pytest.approx({"nonexistent_object": 0.0, "manipulation_planning": 1 / 3,
                                               "task_planning": 0.0, "wrong_goal": 1 / 3}, abs=1e-6)
    q = row.problem_quality
    assert q["n"] == 3
    assert q["objects_f1"] == pytest.approx(2.5 / 3, abs=1e-6)
    assert q["init_f1"] == pytest.approx(0.6, abs=1e-6)
    assert q["goal_f1"] == pytest.approx(2 / 3, abs=1e-6)
    assert q["plan_solves_ground_truth_rate"] == pytest.approx(1 / 3, abs=1e-6)
    assert row.model_usage is None and "model_usage" not in row.to_dict()


def test_model_usage_is_totalled_and_errors_are_counted(rows: dict) -> None:
    row = rows[("slice_food", 0)]
    assert row.model_usage == {"calls": 4, "cached_calls": 1, "failed_calls": 1, "prompt_tokens": 100,
                               "completion_tokens": 10, "latency_s": 0.75}
    assert row.errors == 1 and row.problem_quality is None
    assert row.time_sd_s == pytest.approx(math.sqrt(2.0), abs=1e-6)


def test_a_single_trial_has_zero_sd(rows: dict) -> None:
    row = rows[("pick_and_place", 3)]
    assert (row.n, row.success_rate, row.time_mean_s, row.time_sd_s) == (1, 1.0, 6.0, 0.0)


def test_the_overall_row_pools_every_trial_of_a_setting(rows: dict) -> None:
    row = rows[("overall", 0)]
    assert row.n == 5 and row.success_rate == pytest.approx(0.4)
    assert row.tp_mean == pytest.approx(7 / 5) and row.time_mean_s == pytest.approx(3.0)
    assert row.time_sd_s == pytest.approx(math.sqrt(10 / 4), abs=1e-6)
    assert row.tasks == 2 and row.task_mean_success_rate == pytest.approx((1 / 3 + 1 / 2) / 2, abs=1e-6)
    assert row.failure_modes["task_planning"] == pytest.approx(0.2)
    assert row.model_usage["calls"] == 4
    assert rows[("overall", 3)].n == 1


def test_rows_come_in_benchmark_order_then_overall(tmp_path: Path) -> None:
    summary = summarize(read_results(write_lines(tmp_path / "results.jsonl", LINES)).lines)
    assert [(r.task, r.max_cp) for r in summary.rows] == [
        ("pick_and_place", 0), ("pick_and_place", 3), ("slice_food", 0), ("overall", 0), ("overall", 3)]


def test_summary_and_report_are_rebuilt_from_results_alone(tmp_path: Path) -> None:
    write_lines(tmp_path / "results.jsonl", LINES)
    outputs = rebuild(tmp_path)
    data = json.loads(outputs.summary_path.read_text())
    assert data["episodes"] == 6 and len(data["rows"]) == 5
    report = outputs.report_path.read_text()
    for png in ("success_by_task.png", "failure_modes.png", "success_vs_cp.png"):
        assert f"]({png})" in report
        assert (tmp_path / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| Pick and Place | 33.3 | 2.00 | 1.33 | 2.33 | 1.53 | 3 |" in report
    assert "## Model usage" in report
