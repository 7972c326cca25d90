"""`eval --protocol paper` against a scripted chat-completions server on 127.0.0.1: an unusable answer
is a failed attempt (never asked again), the loop makes exactly N_CP,max revisions of a problem that
never verifies (a repeated one planned again), and the protocol is pinned and named in summary.json
and the report. A sweep from recorded failures starts from each of them and counts the repairs."""

from __future__ import annotations

import json
from pathlib import Path

from tests.evaluation.conftest import run_eval
from tests.support.openai_server import FakeOpenAIServer
from tests.support.recorded_failures import crowd_location, with_recorded_failure

# pick_and_place/01 with the apple out of both arms' reach: valid, and no plan exists
UNSOLVABLE = """(define (problem p) (:domain cooking)
  (:objects a_bot b_bot - robot tray cutting_board knife_holder plate plate2 bowl - location apple - food
            knife - tool)
  (:init (At apple tray) (At knife knife_holder) (HandEmpty a_bot) (HandEmpty b_bot) (isNotFree knife_holder)
         (isNotFree tray) (isWorkspace cutting_board) (ToolHolder knife_holder) (CanNotReach a_bot apple tray)
         (CanNotReach b_bot apple tray))
  (:goal (and (At apple plate))))"""
SWEEP = ("--tasks", "pick_and_place", "--problems", "1", "--interpreter", "vilain", "--max-cp", "3", "--no-cache",
         "--workers", "1")


def test_the_paper_protocol_counts_unusable_answers_as_attempts_and_never_stops_early(tmp_path: Path, capsys) -> None:
    out = tmp_path / "paper"
    with FakeOpenAIServer() as server:
        # the detector's answer is unusable; so is the first revision; the next two are the same unsolvable problem
        server.push("I see a kitchen.", "no problem here", UNSOLVABLE, UNSOLVABLE)
        code, _, err = run_eval(capsys, *SWEEP, "--protocol", "paper", "--base-url", server.base_url,
                                "--model", "fake-vlm", "--out", str(out))
        assert code == 0, err
        purposes = [request.body["messages"][0]["content"] for request in server.chat_requests]
    assert len(purposes) == 4  # one answer per attempt: nothing is asked again
    (line,) = [json.loads(text) for text in (out / "results.jsonl").read_text().splitlines()]
    record = json.loads((out / line["episode"]).read_text())
    assert record["protocol"] == "paper" and line["protocol"] == "paper"
    attempts = record["attempts"]
    assert len(attempts) == 4 and record["stop"] is None  # N_CP,max + 1, no early stop
    assert [bool(a["interpreter_error"]) for a in attempts] == [True, True, False, False]
    assert [a["stats"]["tp_attempts"] for a in attempts] == [1, 1, 1, 1] and record["tp_attempts"] == 4
    assert attempts[0]["feedback"]["source"] == "task_planner" and attempts[0]["feedback"]["kind"] == "invalid_problem"
    assert [a["feedback"]["kind"] for a in attempts[2:]] == ["unsolvable", "unsolvable"]  # the repeat is planned again
    assert record["failure_mode"] == "task_planning"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["protocol"] == "paper"
    assert json.loads((out / "protocol.json").read_text()) == {"protocol": "paper", "from_recorded_failures": False,
                                                                  "icl_source": "same"}
    report = (out / "report.md").read_text()
    assert "Protocol: paper" in report and "Paper, Table 1" in report

    # a resume must ask for the same protocol
    code, _, err = run_eval(capsys, *SWEEP, "--resume", "--model", "fake-vlm", "--base-url", "http://127.0.0.1:9/v1",
                            "--out", str(out))
    assert code == 2 and "resume with the same --protocol" in err


def test_a_sweep_from_recorded_failures_counts_the_repairs(tmp_path: Path, capsys) -> None:
    """Each recorded wrong interpretation is a start of its own; the summary and report count repairs."""
    bench = with_recorded_failure(tmp_path / "bench", "pick_obstacle_dual", 1, ("(isNotFree plate)",))
    crowd_location(bench, "pick_obstacle_dual", 1, "plate", 0.12, 0.02)  # no room beside the tomato
    out = tmp_path / "repairs"
    code, _, err = run_eval(capsys, "--benchmark", str(bench), "--tasks", "all", "--from-recorded-failures",
                            "--protocol", "paper", "--max-cp", "0,1", "--workers", "1", "--motion-queries", "2000",
                            "--out", str(out))
    assert code == 0, err
    lines = [json.loads(text) for text in (out / "results.jsonl").read_text().splitlines()]
    assert [(ln["max_cp"], ln["start"], ln["success"]) for ln in lines] == [(0, 1, False), (1, 1, True)]
    record = json.loads((out / lines[1]["episode"]).read_text())
    assert record["initial_problem"] == "pick_obstacle_dual/01:recorded_failures/01.pddl"
    assert lines[1]["episode"].endswith("-f1.json")
    repairs = json.loads((out / "summary.json").read_text())["recorded_failure_repairs"]
    assert [(r["task"], r["max_cp"], r["starts"], r["repaired"]) for r in repairs] == [
        ("pick_obstacle_dual", 0, 1, 0), ("pick_obstacle_dual", 1, 1, 1), ("overall", 0, 1, 0), ("overall", 1, 1, 1)]
    assert "| Pick Obstacle Dual | ViLaIn-TAMP (rules, true state), CP (N=1) | 1 | 1 | 1 of 1 |" in \
        (out / "report.md").read_text()
    code, _, err = run_eval(capsys, "--benchmark", str(bench), "--tasks", "all", "--from-recorded-failures",
                            "--methods", "baseline", "--interpreter", "vilain", "--out", str(tmp_path / "no"))
    assert code == 2 and "the baseline writes plans, not problems" in err


def test_settings_the_problems_cannot_serve_are_refused_before_anything_runs(tmp_path: Path, capsys) -> None:
    """Not one error line an episode: the packaged problems have no photo, and a benchmark without
    the task named cannot give in-context examples from it. Nothing is written."""
    endpoint = ("--interpreter", "vilain", "--model", "fake-vlm", "--base-url", "http://127.0.0.1:9/v1")
    code, _, err = run_eval(capsys, "--tasks", "pick_and_place", "--problems", "1", *endpoint, "--observation", "photo",
                            "--out", str(tmp_path / "photo"))
    assert code == 2 and "--observation photo: 1 problem(s) swept have no photo" in err
    bench = with_recorded_failure(tmp_path / "bench", "pick_obstacle_dual", 1, ("(isNotFree plate)",))
    code, _, err = run_eval(capsys, "--benchmark", str(bench), "--tasks", "pick_obstacle_dual", *endpoint, "--icl", "1",
                            "--icl-source", "reachability", "--out", str(tmp_path / "icl"))
    assert code == 2 and "--icl-source reachability: the benchmark swept has no reachability problems" in err
    assert not (tmp_path / "photo").exists() and not (tmp_path / "icl").exists()
