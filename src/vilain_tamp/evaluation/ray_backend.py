"""The `ray` backend of a sweep: the pending episodes as Ray tasks, recorded by the driver.

Only where the episodes run changes. The driver (this process) still holds the sweep's lock and
is the only writer: each finished task's `JobOutcome` goes to the sweep's `EpisodeRecorder`,
exactly as a local worker's does, so results.jsonl gets each episode once, a killed driver loses
only the episodes in flight (its tasks die with it: Ray ends a dead driver's tasks) and `--resume`
picks up from results.jsonl.

Each episode runs in a fresh process, as locally: OMPL's global random state, MuJoCo models and
caches never carry over, which is what makes the results independent of the backend and of the
number of workers. Two ways (`ray_workers`):

- "warm" (the default): one long-lived actor per CPU the sweep may use, each with a fork server
  started once; every episode runs in a child forked from it (evaluation/ray_warm.py, which says
  why nothing leaks). An episode costs a fork, as with the local runner.
- "fresh": a new Ray worker per episode (`max_calls=1`, a task retried RETRIES times when its
  worker or node dies). Each worker imports Python, Ray, MuJoCo and OMPL cold: seconds an episode
  on a 2-core machine (benchmarks/warm_workers.py). Kept for clusters where long-lived actors are
  unwelcome, and as the reference the warm workers are checked against.

With `address` (or RAY_ADDRESS, as `ray job submit` sets it) the driver joins that cluster
("auto", "HOST:PORT", or "ray://HOST:PORT" through Ray Client); without, it starts a cluster of
`workers` CPUs for the sweep, bound to 127.0.0.1, no dashboard, no usage reporting, and stops it
at the end. At most `workers` episodes are in flight
on a cluster when given (a shared cluster keeps room for others), else (fresh workers) twice its
CPUs, so the next episode is queued when one ends, or (warm workers) one per CPU, each actor given
its next episode as soon as it hands back one. Ctrl-C or an error cancels every task in flight
(fresh) or kills every actor (warm).

When an episode asks a model, the endpoints' limits (--max-concurrent, --rpm, --tpm, 429
cool-downs) are held by one named actor per sweep (models/throttle_ray.py), created here on the
driver's node; each job's settings name it instead of the local limits directory.
"""

from __future__ import annotations

import hashlib
import importlib.util
import logging
import os
import re
import socket
from collections import deque
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator

from vilain_tamp.errors import InputError
from vilain_tamp.evaluation.grid import EpisodeJob
from vilain_tamp.evaluation.ray_in_flight import RETRIES, InFlight
from vilain_tamp.models.throttle_ray import NAMESPACE, ActorPlace, start_limits_actor
from vilain_tamp.workers import default_workers

if TYPE_CHECKING:
    from vilain_tamp.evaluation.recorder import EpisodeRecorder

INSTALL_HINT = "pip install 'vilain-tamp[ray]'"
LOCAL_STORE_BYTES = 512 * 1024 * 1024  # the local cluster's object store: results in flight only
_ADDRESS = re.compile(r"(auto|(ray://)?[A-Za-z0-9_.\-]+:\d{1,5}|(ray://)?\[[0-9A-Fa-f:.]+\]:\d{1,5})")
#: set while the sweep's own cluster starts: its processes listen on 127.0.0.1 and report to nobody
_LOOPBACK_ENV = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0", "RAY_USAGE_STATS_ENABLED": "0"}


def require_ray() -> None:
    """An InputError saying how to install Ray when it is missing (found without importing it)."""
    if importlib.util.find_spec("ray") is None:
        raise InputError(f"--backend ray needs Ray, which is not installed: {INSTALL_HINT}")


def check_address(address: str) -> str:
    """`address` as Ray takes it, or an InputError saying the forms it may have."""
    text = address.strip()
    if not _ADDRESS.fullmatch(text):
        raise InputError(f"--address: {address!r} is not a Ray cluster address (auto, HOST:PORT or ray://HOST:PORT)")
    return text


def limits_place(out: Path) -> ActorPlace:
    """The sweep's limits actor: named from this host and the sweep directory, one per sweep."""
    where = f"{socket.gethostname()}:{Path(out).resolve()}"
    return ActorPlace(NAMESPACE, "limits-" + hashlib.sha256(where.encode("utf-8")).hexdigest()[:16])


@dataclass(frozen=True)
class Cluster:
    """The cluster a sweep runs on: started for it (local), or joined."""

    started_here: bool
    address: str | None = None  # None: joined through the caller's own connection

    def text(self, ray: Any) -> str:
        cpus = int(ray.cluster_resources().get("CPU", 0))
        if self.started_here:
            return f"a local cluster of {cpus} CPUs"
        nodes = sum(1 for node in ray.nodes() if node.get("Alive"))
        where = f"the cluster at {self.address}" if self.address else "the connected cluster"
        return f"{where}: {nodes} node{'s' if nodes != 1 else ''}, {cpus} CPUs"


def run_on_ray(todo: list[EpisodeJob], out: Path, *, workers: int | None, address: str | None,
               recorder: "EpisodeRecorder", ray_workers: str = "warm") -> str:
    """Run `todo` on Ray, on warm actors or fresh workers (`ray_workers`), each result recorded by
    `recorder` as it finishes; returns where they ran."""
    with connected(address, workers) as cluster:
        import ray

        from vilain_tamp.evaluation.ray_task import TaskContext, code_fingerprint, forwarded_environ

        place = limits_place(out) if any(job.settings.needs_model() for job in todo) else None
        actor = start_limits_actor(place) if place is not None else None
        context = TaskContext(forwarded_environ(), ray.get_runtime_context().get_node_id(),
                              None if cluster.started_here else code_fingerprint())
        jobs = [task_job(job, place) for job in todo]
        limit = None if cluster.started_here else workers  # a cluster started here has `workers` CPUs
        try:
            if ray_workers == "fresh":
                _run(ray, jobs, context, InFlight(limit, per_cpu=2), recorder)
            else:
                from vilain_tamp.evaluation.ray_warm import run_warm

                run_warm(ray, jobs, context, limit, recorder)
        finally:
            if actor is not None:
                ray.kill(actor)
        return f"on Ray ({cluster.text(ray)})"


def task_job(job: EpisodeJob, place: ActorPlace | None) -> EpisodeJob:
    """The job as sent to a task: a model episode's limits are the sweep's actor, not a local directory."""
    if place is None or not job.settings.needs_model():
        return job
    return replace(job, settings=replace(job.settings, limits_dir=place.text()))


@lru_cache(maxsize=1)
def fresh_episode_task() -> Any:
    import ray

    from vilain_tamp.evaluation.ray_task import run_episode

    return ray.remote(num_cpus=1, max_calls=1, max_retries=RETRIES)(run_episode)


def _run(ray: Any, jobs: list[EpisodeJob], context: Any, limit: "InFlight", recorder: "EpisodeRecorder") -> None:
    """Keep up to `limit` tasks in flight, in key order, and record each as it finishes."""
    task = fresh_episode_task()
    waiting = deque(jobs)
    running: dict[Any, EpisodeJob] = {}
    try:
        while waiting or running:
            while waiting and len(running) < limit.now(ray):
                job = waiting.popleft()
                running[task.options(name=f"episode {job.key.slug()}").remote(job, context)] = job
            (ready, *_), _ = ray.wait(list(running), num_returns=1)
            job = running.pop(ready)
            try:
                result = ray.get(ready)
            except Exception as error:  # noqa: BLE001 - the worker or its node died, retries used up
                result = error
            recorder.finished(job, result)
    except BaseException:
        for ref in running:
            try:
                ray.cancel(ref, force=True)
            except Exception:  # noqa: BLE001 - the cluster is going too: nothing left to cancel
                pass
        raise


@contextmanager
def connected(address: str | None, workers: int | None) -> Iterator[Cluster]:
    """Connected to Ray for the sweep: the cluster at `address` (or RAY_ADDRESS), else one started here.

    A process already connected (`ray.init` called by the caller) keeps its connection, and the
    caller's cluster is not stopped."""
    import ray

    if ray.is_initialized():
        yield Cluster(False, address)
        return
    quiet: dict[str, Any] = dict(namespace=NAMESPACE, logging_level=logging.ERROR, log_to_driver=False)
    given = "--address" if address else "RAY_ADDRESS"
    address = address or os.environ.get("RAY_ADDRESS") or None  # as `ray job submit` sets it
    if address is not None:
        _listening(check_address(address), given)
        try:
            with _single_machine() if _is_loopback(address) else nullcontext():
                ray.init(address=check_address(address), **quiet)
        except (ConnectionError, RuntimeError, ValueError) as error:  # nothing there; ray:// without ray[client]
            detail = " ".join(str(error).split())[:300]
            raise InputError(f"{given} {address}: cannot join a Ray cluster there ({detail})") from None
    else:
        start_local_cluster(workers or default_workers(), **quiet)
    try:
        yield Cluster(address is None, address)
    finally:
        ray.shutdown()


def start_local_cluster(cpus: int, **options: Any) -> None:
    """`ray.init` of a one-machine cluster of `cpus` CPUs listening on 127.0.0.1 only."""
    import ray

    with _single_machine():
        ray.init(address="local", num_cpus=cpus, num_gpus=0, include_dashboard=False, _node_ip_address="127.0.0.1",
                 object_store_memory=LOCAL_STORE_BYTES, **options)
    host = ray.get_runtime_context().gcs_address.rpartition(":")[0]
    if host != "127.0.0.1":  # pragma: no cover - a Ray that ignores _single_machine
        ray.shutdown()
        raise RuntimeError(f"the local Ray cluster listens on {host}, not 127.0.0.1: refusing to run the sweep on it")


#: how long the driver waits for a cluster's address to answer before it says nothing is there
#: (ray.init itself retries for many minutes)
CONNECT_TIMEOUT_S = 5.0


def _listening(address: str, given: str) -> None:
    """An InputError when nothing accepts a TCP connection at HOST:PORT ("auto" is Ray's to find)."""
    if address == "auto":
        return
    host, _, port = address.removeprefix("ray://").rpartition(":")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as error:
        raise InputError(f"{given} {address}: cannot join a Ray cluster there (nothing answers: "
                         f"{error.strerror or error})") from None


def _is_loopback(address: str) -> bool:
    host = address.removeprefix("ray://").rpartition(":")[0].strip("[]")
    return host in ("127.0.0.1", "localhost", "::1")


@contextmanager
def _single_machine() -> Iterator[None]:
    """Ray as a one-machine cluster while a connection is made: 127.0.0.1 stays 127.0.0.1.

    Ray turns 127.0.0.1 into the machine's outward address, for the cluster it starts and for one
    it joins, unless told the cluster is single-machine (RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0, read
    when ray is imported, so the flag it sets is switched too). Processes started meanwhile inherit
    the environment set here; usage reporting is off for them."""
    from ray._private import ray_constants

    saved_env = {name: os.environ.get(name) for name in _LOOPBACK_ENV}
    saved_flag = ray_constants.ENABLE_RAY_CLUSTER
    os.environ.update(_LOOPBACK_ENV)
    ray_constants.ENABLE_RAY_CLUSTER = False
    try:
        yield
    finally:
        ray_constants.ENABLE_RAY_CLUSTER = saved_flag
        for name, value in saved_env.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value
