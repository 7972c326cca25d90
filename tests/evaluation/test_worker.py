"""A worker hands back a record, or the one-line reason an episode could not run, never an exception."""

from __future__ import annotations

from vilain_tamp.evaluation.grid import EpisodeJob
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.worker import run_job
from vilain_tamp.pipeline.methods import MethodSettings


def job(problem: int) -> EpisodeJob:
    key = EpisodeKey("pick_and_place", problem, "vilain-tamp", "rules", 0, 0, 0)
    return EpisodeJob(key, 0, "Put the apple on the plate.", 0, MethodSettings(), 30.0)


def test_an_episode_that_cannot_start_comes_back_as_a_reason() -> None:
    outcome = run_job(job(99))
    assert outcome.record is None and outcome.key.problem == 99
    assert outcome.error.startswith("InputError: task 'pick_and_place' has no problem 99")
    assert "\n" not in outcome.error


def test_an_episode_comes_back_as_its_record() -> None:
    outcome = run_job(job(1))
    assert outcome.error is None
    assert outcome.record["success"] is True and outcome.record["problem_id"] == 1


def test_an_instruction_the_interpreter_cannot_read_is_a_recorded_failure() -> None:
    from dataclasses import replace

    from vilain_tamp.evaluation.result_line import ResultLine

    outcome = run_job(replace(job(1), instruction="Frobnicate the apple vigorously."))
    assert outcome.error is None and outcome.record is not None
    record = outcome.record
    assert (record["success"], record["plan_found"], record["failure_mode"]) == (False, False, "task_planning")
    assert "Frobnicate" in record["error"] and record["attempts"][0]["feedback"]["source"] == "interpreter"
    line = ResultLine.from_record(job(1).key, record, 0, "episodes/x.json", label="feasible")
    assert line.failure_kind == "unread_instruction" and line.error


def test_the_record_says_whether_the_instruction_was_read_or_refused() -> None:
    from dataclasses import replace

    assert run_job(job(1)).record["instruction_read"] == "right"
    assert run_job(replace(job(1), instruction="Frobnicate the apple vigorously.")).record["instruction_read"] == "refused"
