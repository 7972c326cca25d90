"""Misreads (a wrong goal accepted) are counted apart from refusals: in records, lines, summaries, report."""

from __future__ import annotations

from pathlib import Path

from tests.evaluation.conftest import line, write_lines
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.evaluation.reading_report import reading_section
from vilain_tamp.evaluation.results_file import read_results
from vilain_tamp.evaluation.summary import summarize
from vilain_tamp.pipeline.reading import instruction_read
from vilain_tamp.symbolic import load_domain, parse_problem


def _read(data: dict, reading: str | None, paraphrase: int = 0) -> dict:
    return {**data, "instruction_read": reading, "paraphrase": paraphrase}


def test_summary_rows_count_right_refused_and_wrong_apart(tmp_path: Path) -> None:
    lines = [
        _read(line("pick_and_place", 1), "right"),
        _read(line("pick_and_place", 2, success=False, failure_mode="task_planning"), "refused", paraphrase=1),
        _read(line("pick_and_place", 3, success=False, plan_found=True, failure_mode="wrong_goal"), "wrong",
              paraphrase=2),
        _read(line("pick_and_place", 4), "right", paraphrase=1),
    ]
    summary = summarize(read_results(write_lines(tmp_path / "results.jsonl", lines)).lines)
    row = next(r for r in summary.rows if r.task == "pick_and_place")
    assert row.instruction_reading == {"right": 2, "refused": 1, "wrong": 1}
    assert row.paraphrase_reading == {"right": 1, "refused": 1, "wrong": 1}
    assert row.to_dict()["instruction_reading"]["wrong"] == 1
    text = "\n".join(reading_section(summary))
    assert "| 4 | 2 | 1 | 1 | 3 | 1 | 1 | 1 |" in text and "misread" in text


def test_older_lines_without_a_reading_leave_the_summary_as_it_was(tmp_path: Path) -> None:
    summary = summarize(read_results(write_lines(tmp_path / "results.jsonl", [line()])).lines)
    assert "instruction_reading" not in summary.rows[0].to_dict() and not reading_section(summary)


def test_a_record_says_right_for_the_ground_truth_goal_and_wrong_for_another() -> None:
    domain = load_domain()
    problem = load_problem("pick_and_place", 1)
    truth = problem.ground_truth(domain)
    text = problem.problem_path.read_text()
    assert instruction_read(truth, text, domain) == "right"
    misread = text.replace("(At apple plate)", "(At apple bowl)")
    assert parse_problem(misread, domain).problem is not None
    assert instruction_read(truth, misread, domain) == "wrong"
    assert instruction_read(None, text, domain) is None and instruction_read(truth, "", domain) is None
