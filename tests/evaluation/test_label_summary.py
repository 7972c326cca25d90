"""Success per feasibility label: an infeasible problem is answered right only by reporting it so."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.evaluation.conftest import line, write_lines
from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.evaluation.grid import SweepGrid, expand
from vilain_tamp.evaluation.label_report import label_section
from vilain_tamp.evaluation.results_file import read_results
from vilain_tamp.evaluation.summary import summarize
from vilain_tamp.pipeline.methods import MethodSettings


def labelled(label: str | None, **fields) -> dict:
    data = line(**fields)
    if label is not None:
        data["label"] = label
    return data


LINES = [
    labelled("feasible", problem=1, success=True),
    labelled("feasible", problem=2, success=False, failure_mode="manipulation_planning"),
    labelled("needs_correction", problem=3, success=True),
    # infeasible: reported as such (no plan), a false plan, and an episode ended by an error
    labelled("infeasible", problem=4, success=False, failure_mode="manipulation_planning"),
    labelled("infeasible", problem=5, success=False, plan_found=True, failure_mode="wrong_goal"),
    labelled("infeasible", problem=6, success=False, failure_mode="task_planning", error="model down"),
    labelled(None, problem=7, success=True),  # a line from before labels: not counted
    labelled("feasible", problem=8, success=False, failure_mode="task_planning", failure_kind="model_unavailable"),
]


@pytest.fixture
def rows(tmp_path: Path) -> dict:
    path = write_lines(tmp_path / "results.jsonl", LINES)
    return {r.label: r for r in summarize(read_results(path).lines).labels}


def test_infeasible_counts_as_correct_only_when_reported_without_a_plan(rows: dict) -> None:
    row = rows["infeasible"]
    assert row.n == 3
    assert row.correct_rate == pytest.approx(1 / 3, abs=1e-6)
    assert row.success_rate == 0.0
    assert (row.false_plans, row.errors) == (1, 1)


def test_feasible_labels_count_successes_and_leave_out_unlabelled_and_unserved_lines(rows: dict) -> None:
    assert (rows["feasible"].n, rows["feasible"].correct_rate) == (2, 0.5)
    assert (rows["needs_correction"].n, rows["needs_correction"].correct_rate) == (1, 1.0)
    assert list(rows) == ["feasible", "needs_correction", "infeasible"]


def test_summary_json_and_report_carry_the_label_rows(tmp_path: Path) -> None:
    path = write_lines(tmp_path / "results.jsonl", LINES)
    summary = summarize(read_results(path).lines)
    data = json.loads(json.dumps(summary.to_dict()))
    assert [row["label"] for row in data["labels"]] == ["feasible", "needs_correction", "infeasible"]
    text = "\n".join(label_section(summary.labels))
    assert "| ViLaIn-TAMP (rules, true state), No-CP | infeasible | 3 | 33.3 | 0.0 | 1 | 1 |" in text


def test_a_line_with_an_unknown_label_is_refused(tmp_path: Path) -> None:
    path = write_lines(tmp_path / "results.jsonl", [labelled("maybe")])
    read = read_results(path)
    assert not read.lines and read.skipped and "label" in read.skipped[0].reason


def test_the_packaged_benchmark_labels_every_problem_and_the_jobs_carry_them() -> None:
    problems = list_problems()
    labels = {p.id: p.label for p in problems}
    assert labels["pick_and_place/07"] == "infeasible"
    assert all(label in ("feasible", "needs_correction", "infeasible") for label in labels.values())
    assert {p.id for p in problems if p.label == "infeasible"} == {p.id for p in problems if p.infeasible}
    jobs = expand(SweepGrid(tasks=("pick_and_place",), settings=(MethodSettings(),), max_cps=(0,), icls=(0,)))
    assert {job.key.problem: job.label for job in jobs}[7] == "infeasible"


def test_a_stored_label_is_read_and_a_bad_one_refused(tmp_path: Path) -> None:
    import shutil

    from vilain_tamp.benchmark.dataset import benchmark_dir
    from vilain_tamp.errors import InputError

    folder = tmp_path / "pick_and_place" / "01"
    shutil.copytree(benchmark_dir() / "pick_and_place" / "01", folder)
    meta = json.loads((folder / "instruction.json").read_text())
    (folder / "instruction.json").write_text(json.dumps({**meta, "label": "needs_correction"}))
    assert list_problems("pick_and_place", tmp_path)[0].label == "needs_correction"
    (folder / "instruction.json").write_text(json.dumps({**meta, "label": "sometimes"}))
    with pytest.raises(InputError, match="'label' must be one of"):
        list_problems("pick_and_place", tmp_path)


def test_a_null_label_is_derived_and_one_contradicting_the_infeasible_reason_is_refused(tmp_path: Path) -> None:
    import shutil

    from vilain_tamp.benchmark.dataset import benchmark_dir
    from vilain_tamp.errors import InputError

    folder = tmp_path / "pick_and_place" / "07"
    shutil.copytree(benchmark_dir() / "pick_and_place" / "07", folder)
    meta = json.loads((folder / "instruction.json").read_text())
    assert meta["infeasible"]
    (folder / "instruction.json").write_text(json.dumps({**meta, "label": None}))
    assert list_problems("pick_and_place", tmp_path)[0].label == "infeasible"
    (folder / "instruction.json").write_text(json.dumps({**meta, "label": "feasible"}))
    with pytest.raises(InputError, match="must agree"):
        list_problems("pick_and_place", tmp_path)


def test_an_empty_error_text_is_no_error_for_the_label_verdict(tmp_path: Path) -> None:
    path = write_lines(tmp_path / "results.jsonl", [labelled("infeasible", success=False, error="")])
    (row,) = summarize(read_results(path).lines).labels
    assert (row.correct_rate, row.errors) == (1.0, 0)
