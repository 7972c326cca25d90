"""Running a sweep: skip what is already recorded, run the rest in fresh processes, log each one.

Each episode runs in its own child process (`max_tasks_per_child=1`, started by a fork server
that has only imported the code, or by spawn), so no OMPL or MuJoCo state leaks between episodes
and the results do not depend on the number of workers. The parent is the only writer: when an
episode finishes it writes episodes/<key>.json, then appends the episode's line to results.jsonl
(flushed and fsynced). Beside each record go its verified trajectories (<key>.trajectories.json,
named in the record) and, with --execute, its full execution records (<key>.executions.json),
both written before the line. Killing the sweep loses only the episodes in flight; `resume`
skips every key already in results.jsonl and first moves its unreadable lines aside
(results.jsonl.torn).
The whole run holds the directory's `SweepLock`, so two sweeps never write one results file.
Before any episode runs, the sweep is pinned to this process's environment (environment.json,
evaluation/sweep_environment.py): a resume in an environment that would change the results is
refused unless allowed.

Where the episodes run is the backend's business: `local` (this module: a process pool on this
machine) or `ray` (evaluation/ray_backend.py: Ray tasks on a cluster). Either hands each finished
episode to the same `EpisodeRecorder` (evaluation/recorder.py), so the files written, the resume
and the results are the same whichever ran them.
"""

from __future__ import annotations

import time
from concurrent.futures import Future, as_completed
from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.errors import InputError
from vilain_tamp.evaluation.grid import EpisodeJob
from vilain_tamp.evaluation.progress import SweepProgress
from vilain_tamp.evaluation.recorder import EpisodeRecorder, SweepOutcome
from vilain_tamp.evaluation.results_file import (
    RESULTS_NAME,
    ReadResults,
    ResultsAppender,
    SweepLock,
    read_results,
    repair_results,
)
from vilain_tamp.evaluation.sweep_environment import pin_environment
from vilain_tamp.workers import default_workers, fresh_process_pool, stop_pool

if TYPE_CHECKING:
    from vilain_tamp.evaluation.worker import JobOutcome

WORKER_MODULE = "vilain_tamp.evaluation.worker"
BACKENDS = ("local", "ray")
RAY_WORKERS = ("warm", "fresh")  # how Ray runs the episodes (evaluation/ray_backend.py)


def pending_jobs(jobs: list[EpisodeJob], existing: ReadResults, resume: bool, results_path: Path) -> list[EpisodeJob]:
    """The jobs still to run; refuses to mix a new sweep into old results without --resume."""
    if not resume and (existing.lines or existing.skipped):
        raise InputError(f"{results_path} already holds {len(existing.lines)} episodes: add --resume to continue "
                         "that sweep, or choose another --out")
    done = existing.by_key()
    for job in jobs:
        line = done.get(job.key)
        if line is not None and line.seed != job.seed:
            raise InputError(f"{results_path}: episode {job.key.slug()} was run with seed {line.seed}, this sweep "
                             f"would use {job.seed}: resume with the same --seed, or choose another --out")
        if line is not None and _asked(line.execution) != (job.execution.requested() if job.execution else None):
            raise InputError(f"{results_path}: episode {job.key.slug()} was run with other execution settings "
                             f"({_described(_asked(line.execution))}) than this sweep's "
                             f"({_described(job.execution.requested() if job.execution else None)}): resume with the "
                             "same --execute, --execution-modes and --disturb, or choose another --out")
    return [job for job in jobs if job.key not in done]


def _asked(execution: dict | None) -> dict | None:
    return None if execution is None else {"modes": execution.get("modes"), "disturb": execution.get("disturb")}


def _described(asked: dict | None) -> str:
    if asked is None:
        return "no --execute"
    return f"modes {','.join(asked['modes'] or [])}, --disturb {' / '.join(asked['disturb'] or [])}"


def _result(future: Future) -> "JobOutcome | BaseException":
    """The worker's answer, or why its process failed (a crash, a kill)."""
    error = future.exception()
    return future.result() if error is None else error


def run_local(todo: list[EpisodeJob], workers: int, recorder: EpisodeRecorder) -> str:
    """The local backend: a pool of fresh processes on this machine, one per episode."""
    from vilain_tamp.evaluation.worker import run_job

    pool = fresh_process_pool(workers, len(todo), WORKER_MODULE)
    try:
        futures: dict[Future, EpisodeJob] = {pool.submit(run_job, job): job for job in todo}
        for future in as_completed(futures):
            recorder.finished(futures[future], _result(future))
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown(wait=True)
    return _with_workers(workers)


def _with_workers(workers: int) -> str:
    return f"with {workers} worker{'s' if workers != 1 else ''}"


def check_backend(backend: str, address: str | None, ray_workers: str | None = None) -> None:
    """`InputError` unless `backend` is known, and `address` and `ray_workers` are given only with Ray."""
    if backend not in BACKENDS:
        raise InputError(f"unknown backend {backend!r} (backends: {', '.join(BACKENDS)})")
    if address is not None and backend != "ray":
        raise InputError("--address is the Ray cluster to run on: it needs --backend ray")
    if ray_workers is not None and ray_workers not in RAY_WORKERS:
        raise InputError(f"unknown Ray workers {ray_workers!r} (choose from {', '.join(RAY_WORKERS)})")
    if ray_workers is not None and backend != "ray":
        raise InputError("--ray-workers says how Ray runs the episodes: it needs --backend ray")


def run_sweep(jobs: list[EpisodeJob], out: Path, *, workers: int | None, resume: bool,
              show_progress: bool = True, backend: str = "local", address: str | None = None,
              allow_environment_change: bool = False, ray_workers: str | None = None) -> SweepOutcome:
    """Run every job not yet in out/results.jsonl and append each as it finishes.

    `backend` is where the episodes run: "local" (`workers` processes, default the CPUs here) or
    "ray" (Ray tasks: on the cluster at `address`, else on a local cluster of `workers` CPUs
    started for the sweep; docs/ray.md). The results do not depend on it. With Ray, `ray_workers`
    is "warm" (the default: long-lived actors, each forking a fresh child per episode from its fork
    server) or "fresh" (a new Ray worker per episode); every episode runs in a fresh process either way.
    Holds out/.lock throughout: raises `InputError` naming the PID of another sweep holding it.
    A resume whose environment differs from the sweep's in what decides results raises `InputError`
    naming the difference, unless `allow_environment_change` (out/environment.json then lists both).
    """
    check_backend(backend, address, ray_workers)
    if backend == "ray":
        from vilain_tamp.evaluation.ray_backend import require_ray

        require_ray()
    with SweepLock(out):
        return _run_sweep(jobs, out, workers=workers, resume=resume, show_progress=show_progress, backend=backend,
                          address=address, allow_environment_change=allow_environment_change,
                          ray_workers=ray_workers or RAY_WORKERS[0])


def _run_sweep(jobs: list[EpisodeJob], out: Path, *, workers: int | None, resume: bool, show_progress: bool,
               backend: str, address: str | None, allow_environment_change: bool, ray_workers: str) -> SweepOutcome:

    started = time.perf_counter()
    results_path = out / RESULTS_NAME
    existing = read_results(results_path)
    todo = pending_jobs(jobs, existing, resume, results_path)
    pinned = pin_environment(out, current_environment(), has_results=bool(existing.lines or existing.skipped),
                             will_run=bool(todo), allow_change=allow_environment_change)
    keys = {job.key for job in jobs}
    earlier = [line for line in existing.lines if line.key in keys]
    outcome = SweepOutcome(planned=len(jobs), already_done=len(jobs) - len(todo))
    outcome.ran_on = "on Ray" if backend == "ray" else _with_workers(workers or default_workers())
    outcome.environment_note = pinned.note
    if existing.skipped:  # resuming (pending_jobs refuses otherwise): leave a clean file behind
        outcome.moved_aside = repair_results(results_path)
    out.mkdir(parents=True, exist_ok=True)
    with ResultsAppender(results_path) as appender, \
            SweepProgress(len(jobs), len(earlier), sum(line.success for line in earlier), show_progress) as bar:
        recorder = EpisodeRecorder(out, appender, outcome, bar)
        if todo and backend == "ray":
            from vilain_tamp.evaluation.ray_backend import run_on_ray

            outcome.ran_on = run_on_ray(todo, out, workers=workers, address=address, recorder=recorder,
                                        ray_workers=ray_workers)
        elif todo:
            outcome.ran_on = run_local(todo, workers or default_workers(), recorder)
    outcome.wall_s = time.perf_counter() - started
    return outcome
