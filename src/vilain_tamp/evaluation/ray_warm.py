"""Warm Ray workers: a few long-lived actors, each running every episode in a fresh forked child.

A fresh Ray worker per episode (`max_calls=1`, evaluation/ray_backend.py) imports Python, Ray,
MuJoCo and OMPL cold each time: on 2 cores that cost a median 1.5 s an episode beyond the
episode's own time, against 0.1 s with the local pool (benchmarks/warm_workers.py; issue 30 asks
for 0.3 s at most). Warm actors cost 0.1 s too. Here the sweep starts one actor per CPU it may use, and
each actor starts, once, the same fork server the local runner uses (`fresh_process_pool`,
workers/pool.py, preloading evaluation/worker.py). Every episode then runs in a child forked from
that server, so:

- nothing leaks between episodes: each one still runs in a process of its own, forked from a
  server that has only imported code and never run an episode (OMPL's global random state,
  MuJoCo models, planner caches and module-level caches start as in a fresh process);
- nothing is imported cold per episode: the fork costs a few hundredths of a second;
- forking never copies Ray's threads: the fork server is a separate single-threaded process
  started by exec, not the actor (a fork of a threaded process may inherit locks held by
  threads that do not exist in the child).

The actor itself runs no episode code: it checks the machine once (`machine_refusal`), sets the
driver's forwarded variables before its fork server starts (so every child inherits them), and
hands each job to a child, returning the child's outcome.

When an episode's child dies (a crash, the OOM killer) the actor's pool is broken: the actor
starts a new one and runs the episode again, up to RETRIES times, as Ray re-runs a task whose
fresh worker died; then the task fails and the driver records the failure. When the actor or its
node dies, Ray restarts the actor and re-runs its task (`max_restarts`, `max_task_retries`); the
driver then gives that actor's place to a new one. On Ctrl-C or an error the driver kills every
actor: the fork server ends with its actor, and each child with its fork server (the child asked
the kernel for that, workers/pool.py), so no episode runs on.

At most one episode is in flight per actor, and there are `workers` actors when given, else one
per CPU of the cluster (asked again now and then, so the sweep grows with the cluster).
"""

from __future__ import annotations

from collections import deque
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import TYPE_CHECKING, Any

from vilain_tamp.evaluation.grid import EpisodeJob
from vilain_tamp.evaluation.ray_in_flight import RETRIES, InFlight
from vilain_tamp.evaluation.ray_task import TaskContext, apply_environ, machine_refusal, run_checked
from vilain_tamp.workers import fresh_process_pool

if TYPE_CHECKING:
    from vilain_tamp.evaluation.recorder import EpisodeRecorder
    from vilain_tamp.evaluation.worker import JobOutcome

WORKER_MODULE = "vilain_tamp.evaluation.worker"  # what the fork server imports (as the local runner's)
#: the actor's main script: multiprocessing runs the owner's main script again in every child
#: (as __mp_main__), and this one imports Ray: measured about 0.8 s a child until the fork server
#: imported it first (the child's run of it then finds Ray imported)
ACTOR_MAIN = "ray._private.workers.default_worker"
_MANY_TASKS = 1 << 30  # the pool's size is bounded by its one worker, not by a number of tasks


class EpisodeProcessDied(RuntimeError):
    """An episode's forked process died each time it was run (a crash, or killed)."""


class WarmEpisodeWorker:
    """The body of a warm actor: a fork server started once, and a fresh child per episode."""

    def __init__(self, context: TaskContext) -> None:
        self._refusal = machine_refusal(context)
        apply_environ(context.environ)  # before the fork server starts: it and every child inherit them
        self._pool: ProcessPoolExecutor | None = None

    def run(self, job: EpisodeJob) -> "JobOutcome":
        """The job's outcome, from a child forked for it alone (a dead child's job runs again, RETRIES times)."""
        died: BaseException | None = None
        for _ in range(1 + RETRIES):
            pool = self._pool or fresh_process_pool(1, _MANY_TASKS, WORKER_MODULE, also=(ACTOR_MAIN,))
            self._pool = pool
            try:
                return pool.submit(run_checked, job, self._refusal).result()
            except BrokenProcessPool as error:  # the child died: a new pool forks the next one
                died, self._pool = error, None
                pool.shutdown(wait=True)
        raise EpisodeProcessDied(f"episode {job.key.slug()}: its process died {1 + RETRIES} times "
                                 f"(the last: {died})")


def warm_actor_class(ray: Any) -> Any:
    """The actor class: one CPU each; a dead actor is restarted and its episode run again."""
    return ray.remote(num_cpus=1, max_restarts=-1, max_task_retries=RETRIES)(WarmEpisodeWorker)


def run_warm(ray: Any, jobs: list[EpisodeJob], context: TaskContext, workers: int | None,
             recorder: "EpisodeRecorder") -> None:
    """Run `jobs` in key order on warm actors, one in flight each, and record each as it finishes."""
    actor_class = warm_actor_class(ray)
    size = InFlight(workers, per_cpu=1)
    waiting = deque(jobs)
    idle: deque[Any] = deque()
    running: dict[Any, tuple[EpisodeJob, Any]] = {}
    actors: list[Any] = []

    def start(actor: Any) -> None:
        job = waiting.popleft()
        running[actor.run.options(name=f"episode {job.key.slug()}").remote(job)] = (job, actor)

    try:
        while waiting or running:
            while waiting and not idle and len(actors) < size.now(ray):
                actors.append(actor_class.remote(context))
                idle.append(actors[-1])
            while waiting and idle:
                start(idle.popleft())
            (ready, *_), _ = ray.wait(list(running), num_returns=1)
            job, actor = running.pop(ready)
            try:
                result: JobOutcome | BaseException = ray.get(ready)
            except ray.exceptions.RayActorError as error:  # the actor is gone for good: a new one takes its place
                result = error
                actors.remove(actor)
                _kill(ray, actor)
            except Exception as error:  # noqa: BLE001 - the episode's process died, retries used up
                result = error
                idle.append(actor)
            else:
                idle.append(actor)
            if waiting and idle:  # the next episode starts before this one is written
                start(idle.popleft())
            recorder.finished(job, result)
    finally:  # done, interrupted or failed: no actor (nor its fork server, nor a child) outlives the sweep
        for actor in actors:
            _kill(ray, actor)


def _kill(ray: Any, actor: Any) -> None:
    try:
        ray.kill(actor, no_restart=True)
    except Exception:  # noqa: BLE001 - the cluster is going too: nothing left to kill
        pass
