"""One episode as a Ray task: what a worker is sent, what it checks, then `worker.run_job`.

A task receives the `EpisodeJob` (its key, seed, instruction, method settings and the paths of
the benchmark, config file and cassettes) and a `TaskContext` (the few non-secret environment
variables that choose what the sweep calls, and, for machines other than the driver's, the
fingerprint of the driver's code). Nothing else, and never a key: model settings carry only the
*name* of the variable holding a key (`api_key_env`), which each worker reads from its own
environment, as every local worker does.

Paths are used as given, so they must mean the same files on every machine (a shared
filesystem): a worker that cannot read one says so in the episode's failure, naming its host,
instead of planning something else. A worker on another machine whose vilain-tamp differs from
the driver's (another version, other local edits) refuses the episode the same way, so one sweep
never mixes results of two codes.

Importing this module does not import the episode's code (`worker`): a warm Ray worker
(evaluation/ray_warm.py) only forwards jobs to its fork server, which has imported it.
"""

from __future__ import annotations

import hashlib
import os
import socket
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp.evaluation.grid import EpisodeJob

if TYPE_CHECKING:  # the episode's code is imported where the episode runs (a warm worker's fork server)
    from vilain_tamp.evaluation.worker import JobOutcome

#: Environment variables that change what an episode calls and hold no secret: the driver's values
#: go to every worker, so a sweep means the same on every machine. Keys are never among them.
FORWARDED_ENV = ("OPENAI_BASE_URL",)


@dataclass(frozen=True)
class TaskContext:
    """What a task gets besides its job (small, picklable, no secrets)."""

    environ: dict[str, str | None] = field(default_factory=dict)  # FORWARDED_ENV as the driver has them
    driver_node: str | None = None  # the Ray node the driver runs on
    code: str | None = None  # the driver's code fingerprint, checked by workers on other nodes


def forwarded_environ(environ: dict[str, str] | None = None) -> dict[str, str | None]:
    """The driver's values of FORWARDED_ENV (None for one the driver has not set: the worker then
    unsets it too, so no node calls an endpoint of its own)."""
    env = os.environ if environ is None else environ
    return {name: env.get(name) or None for name in FORWARDED_ENV}


def code_fingerprint() -> str:
    """A hash of the installed vilain_tamp package's files (sources, prompts, packaged data)."""
    import vilain_tamp

    root = Path(vilain_tamp.__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
            digest.update(path.relative_to(root).as_posix().encode("utf-8") + b"\0")
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def unreadable(job: EpisodeJob) -> str | None:
    """The first path of the job this machine cannot read, said as the episode's failure."""
    needed = [("--benchmark", job.benchmark, Path.is_dir), ("--model-config", job.settings.config_file, Path.is_file),
              ("--replay", job.settings.replay, Path.is_file)]
    for flag, path, exists in needed:
        if path and not exists(Path(path)):
            return (f"{flag} {path} is not readable on {socket.gethostname()}: give every node of the cluster the "
                    "same path (a shared filesystem), see docs/ray.md")
    return None


def machine_refusal(context: TaskContext) -> str | None:
    """Why this worker's machine must not run the sweep's episodes (None when it may): on a node
    other than the driver's, a vilain-tamp whose code differs from the driver's. Asked once per
    warm worker, once per task of a fresh one."""
    import ray

    if context.code is None or ray.get_runtime_context().get_node_id() == context.driver_node:
        return None
    mine = code_fingerprint()
    if mine == context.code:
        return None
    return (f"{socket.gethostname()} runs another vilain-tamp than the driver (code {mine}, the driver's "
            f"{context.code}): install the same one on every node")


def apply_environ(environ: dict[str, str | None]) -> None:
    """Set (or unset, for None) the driver's FORWARDED_ENV in this process, for it and what it starts."""
    for name, value in environ.items():
        if value is None:
            os.environ.pop(name, None)
        else:
            os.environ[name] = value


def run_checked(job: EpisodeJob, refusal: str | None) -> "JobOutcome":
    """Run the job unless the machine is refused or cannot read the job's paths: then that is its failure."""
    from vilain_tamp.evaluation.worker import JobOutcome, run_job

    problem = refusal or unreadable(job)
    if problem is not None:
        return JobOutcome(job.key, None, problem)
    return run_job(job)


def run_episode(job: EpisodeJob, context: TaskContext) -> "JobOutcome":
    """The body of a fresh-worker Ray task: check the machine can run the job as the driver would, then run it."""
    refusal = machine_refusal(context)
    apply_environ(context.environ)  # a fresh worker per episode: nothing outlives the task
    return run_checked(job, refusal)
