"""results.jsonl survives torn writes and hand edits: bad lines are reported and skipped, good ones kept."""

from __future__ import annotations

import json
from pathlib import Path

from tests.evaluation.conftest import line, write_lines
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.result_line import ResultLine
from vilain_tamp.evaluation.results_file import ResultsAppender, read_results, repair_results


def test_corrupt_lines_are_skipped_with_their_line_numbers(tmp_path: Path) -> None:
    path = tmp_path / "results.jsonl"
    good = [line(problem=n) for n in (1, 2, 3)]
    text = (json.dumps(good[0]) + "\n" + '{"task": "pick_and_place", "prob\n' + json.dumps(good[1]) + "\n"
            + "[1, 2]\n" + json.dumps({**good[2], "success": "yes"}) + "\n" + json.dumps(good[0]) + "\n")
    path.write_bytes(text.encode() + b"\xff\xfe torn")
    read = read_results(path)
    assert [ln.key.problem for ln in read.lines] == [1, 2]
    reasons = {s.number: s.reason for s in read.skipped}
    assert sorted(reasons) == [2, 4, 5, 6, 7]
    assert "not valid JSON" in reasons[2] and "not a JSON object" in reasons[4]
    assert "'success' must be true or false" in reasons[5]
    assert "repeats the episode of line 1" in reasons[6] and reasons[7] == "not UTF-8 text"
    assert all("\n" not in s.message(path) for s in read.skipped)


def test_an_append_after_a_torn_line_starts_a_new_line(tmp_path: Path) -> None:
    path = write_lines(tmp_path / "results.jsonl", [line(problem=1)])
    with path.open("a") as handle:
        handle.write('{"task": "pick_and_pl')  # a write cut short by a kill
    appended = ResultLine.from_dict(line(problem=2))
    with ResultsAppender(path) as appender:
        appender.append(appended)
    read = read_results(path)
    assert [ln.key.problem for ln in read.lines] == [1, 2]
    assert [s.number for s in read.skipped] == [2]
    assert read.by_key()[EpisodeKey("pick_and_place", 2, "vilain-tamp", "rules", 0, 0, 0)] == appended


def test_a_line_round_trips(tmp_path: Path) -> None:
    data = line(problem=4, max_cp=3, sample=2, success=False, failure_mode="wrong_goal", plan_found=True,
                failure_kind="does_not_fit")
    assert ResultLine.from_dict(data).to_dict() == data
    # lines written before failure kinds were recorded still read, with no kind
    del data["failure_kind"]
    assert ResultLine.from_dict(data).failure_kind is None


def test_a_missing_file_reads_as_empty(tmp_path: Path) -> None:
    read = read_results(tmp_path / "results.jsonl")
    assert read.lines == [] and read.skipped == []


def test_repair_moves_every_unreadable_line_aside_and_keeps_the_rest_byte_for_byte(tmp_path: Path) -> None:
    path = tmp_path / "results.jsonl"
    good = [json.dumps(line(problem=n), ensure_ascii=False) for n in (1, 2)]
    path.write_bytes(f"{good[0]}\n[1]\n\n{good[1]}\n{good[0]}\n".encode() + b'{"task": "pick\xff')
    moved = repair_results(path)
    assert [(s.number, s.reason.split(" (")[0]) for s in moved] == [
        (2, "not a result line"), (5, "repeats the episode of line 1"), (6, "not UTF-8 text")]
    assert path.read_text() == f"{good[0]}\n{good[1]}\n"
    assert (tmp_path / "results.jsonl.torn").read_bytes() == f"[1]\n{good[0]}\n".encode() + b'{"task": "pick\xff\n'
    assert read_results(path).skipped == [] and repair_results(path) == []  # clean: nothing more to do
