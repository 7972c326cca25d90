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
