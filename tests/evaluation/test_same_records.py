"""Comparing two sweeps' records: measured times are ignored, any other difference is named."""

from __future__ import annotations

import json
from pathlib import Path

from tests.evaluation.conftest import line, write_lines
from vilain_tamp.evaluation.same_records import first_difference, record_differences, without_times


def _sweep(directory: Path, plan: list[str], total_s: float) -> Path:
    write_lines(directory / "results.jsonl", [line(total_s=total_s)])
    record = {"plan": plan, "time": {"total_s": total_s}, "attempts": [{"time_s": total_s, "ok": True}]}
    (directory / "episodes").mkdir(parents=True, exist_ok=True)
    (directory / "episodes" / "pick_and_place-01.json").write_text(json.dumps(record), encoding="utf-8")
    return directory


def test_sweeps_that_differ_only_in_their_times_have_the_same_records(tmp_path: Path) -> None:
    first = _sweep(tmp_path / "a", ["(pick left apple)", "(place left apple plate)"], 1.0)
    second = _sweep(tmp_path / "b", ["(pick left apple)", "(place left apple plate)"], 2.5)
    assert record_differences(first, second) == []


def test_a_different_plan_is_named_by_file_and_place(tmp_path: Path) -> None:
    first = _sweep(tmp_path / "a", ["(pick left apple)", "(place left apple plate)"], 1.0)
    second = _sweep(tmp_path / "b", ["(pick right apple)", "(place left apple plate)"], 1.0)
    assert record_differences(first, second) == [
        "episodes/pick_and_place-01.json: .plan[0]: '(pick left apple)' against '(pick right apple)'"]


def test_first_difference_says_what_is_missing_and_lengths() -> None:
    assert first_difference({"a": 1}, {"a": 1, "b": 2}) == ".b (only in the second)"
    assert first_difference([1, 2], [1]) == "the list (2 items against 1)"
    assert without_times({"time": 1, "n": [{"total_s": 2, "k": 3}]}) == {"n": [{"k": 3}]}
