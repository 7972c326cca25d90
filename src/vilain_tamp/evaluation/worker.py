"""One episode in a worker process: load the problem, run the method, hand back the record.

With `eval --execute` the worker then executes the verified plan in physics from its stored
trajectories, in each mode and disturbance setting of the job (evaluation/execution_sweep.py).

The harness runs every job in a fresh process (one task per child), so OMPL's global random
state, MuJoCo models and caches never carry over from one episode to the next and the results do
not depend on how many workers there are. Importing this module also imports what an episode
needs, so a fork server that preloads it starts each child warm.
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass
from typing import Any

# The imports named `_...` (noqa F401) are warm imports: what an episode imports on first use,
# imported here so a fork server's children have it already (measured: a fresh child spent 0.16 s
# of a 0.27 s pick-and-place episode importing these).
import numpy.random  # noqa: F401

from vilain_tamp.benchmark.dataset import BenchmarkProblem, load_problem
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.evaluation.execution_sweep import execute_verified
from vilain_tamp.evaluation.grid import EpisodeJob
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.execution import executor as _executor  # noqa: F401  (warm import, for --execute)
from vilain_tamp.interpreter.rules import interpreter as _rules, reviser as _rules_reviser  # noqa: F401  (warm import)
from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.motion import cooking_skills as _cooking_skills, stages as _stages  # noqa: F401
from vilain_tamp.pipeline import planning_poses as _planning_poses, run as _run, solution as _solution  # noqa: F401
from vilain_tamp.pipeline.methods import run_with, unread_instruction
from vilain_tamp.pipeline.run import GivenProblem
from vilain_tamp.symbolic import compare as _compare, fd_fast as _fd_fast  # noqa: F401
from vilain_tamp.tamp import facts as _facts  # noqa: F401  (warm import)
from vilain_tamp.tamp.solve import KitchenCache, TampBudget

_fd_fast.preload()
current_environment()  # collected once in the fork server: every child's records name it at no cost

try:  # warm import only: no OMPL state is created here
    from ompl import base as _ob, geometric as _og, util as _ou  # noqa: F401
except ImportError:  # pragma: no cover - ompl is a hard dependency
    pass


@dataclass(frozen=True)
class JobOutcome:
    """The record of a finished episode, or the one-line reason it could not be run at all."""

    key: EpisodeKey
    record: dict[str, Any] | None
    error: str | None = None
    solution: dict[str, Any] | None = None  # the verified trajectories (written beside the record)
    executions: list[dict[str, Any]] | None = None  # with --execute: one compact run per mode and setting
    execution_records: list[dict[str, Any]] | None = None  # their full execution records


def recorded_failure(problem: BenchmarkProblem, start: int) -> GivenProblem:
    """The problem's `start`-th recorded wrong interpretation, as the problem an episode starts from."""
    failure = problem.recorded_failures[start - 1]
    text = (problem.directory / failure.file).read_text(encoding="utf-8")
    return GivenProblem(text, f"{problem.id}:{failure.file}")


def run_job(job: EpisodeJob) -> JobOutcome:
    """Run one episode; an internal error comes back as data, so one bad episode stops nothing."""
    try:
        problem = load_problem(job.key.task, job.key.problem, job.benchmark)
        spec = problem.episode_spec(job.instruction)
        budget = TampBudget(motion_time_s=job.motion_time_s, seed=job.seed, motion_queries=job.motion_queries)
        cache = KitchenCache()
        given = recorded_failure(problem, job.key.start) if job.key.start else None
        try:
            record = run_with(job.settings, spec, max_cp=job.key.max_cp, seed=job.seed, budget=budget, cache=cache,
                              initial_problem=given)
        except InstructionError as error:  # the benchmark's words, not a user's: the interpreter failed them
            record = unread_instruction(job.settings, spec, job.key.max_cp, job.seed, error)
        if job.execution is None:
            return JobOutcome(job.key, record.to_dict(), solution=record.solution)
        if spec.ground_truth is None:  # a benchmark problem always has one: this is a bug, reported as one
            raise RuntimeError(f"{job.key.slug()}: the benchmark problem has no ground truth to execute towards")
        solution = record.solution if record.plan_found else None
        runs, full = execute_verified(job.execution, solution, spec.scene, tuple(spec.ground_truth.goal), job.seed,
                                      cache)
        return JobOutcome(job.key, record.to_dict(), solution=record.solution, executions=runs,
                          execution_records=full)
    except Exception as error:  # noqa: BLE001 - reported per episode, the sweep goes on
        where = traceback.extract_tb(error.__traceback__)[-1] if error.__traceback__ else None
        at = f" (at {where.filename.rsplit('/', 1)[-1]}:{where.lineno})" if where else ""
        message = " ".join(str(error).split()) or type(error).__name__
        return JobOutcome(job.key, None, f"{type(error).__name__}: {message}{at}")
