"""A local Ray cluster for a test module, started as a sweep starts its own (127.0.0.1 only), and
the check that it leaves no process behind.

Ray picks free ports, so each pytest-xdist worker may hold a cluster of its own at once.
"""

from __future__ import annotations

import logging
import os
import time
from pathlib import Path
from typing import Iterator

import pytest

_PROC = Path("/proc")


def _alive(pid: int) -> bool:
    """Whether `pid` is a process that has not ended (a zombie has)."""
    try:
        state = (_PROC / str(pid) / "stat").read_text().rpartition(")")[2].split()[0]
    except (OSError, IndexError):
        return False
    return state != "Z"


def _is_ray(pid: int) -> bool:
    """Whether `pid` runs Ray's code: its program or script is Ray's (not merely an argument naming
    a path of Ray's: a fork server started after `import ray` lists Ray's sys.path entries)."""
    try:
        argv = (_PROC / str(pid) / "cmdline").read_bytes().split(b"\0")
    except OSError:
        return False
    return argv[0].startswith(b"ray::") or any(b"/ray/" in part for part in argv[:2])


def descendants(root: int, only_ray: bool = True) -> set[int]:
    """Every living process below `root` (children, their children, ...), read from /proc; only
    Ray's own (not, say, a fork server of an earlier local sweep) unless `only_ray` is False."""
    parents: dict[int, int] = {}
    for entry in _PROC.iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rpartition(")")[2].split()
                parents[int(entry.name)] = int(fields[1])
            except (OSError, IndexError, ValueError):
                continue
    found, frontier = set(), {root}
    while frontier:
        frontier = {pid for pid, parent in parents.items() if parent in frontier and pid not in found}
        found |= frontier
    return {pid for pid in found if _alive(pid) and (not only_ray or _is_ray(pid))}


def wait_gone(pids: set[int], timeout_s: float = 60.0) -> set[int]:
    """The pids still alive after waiting up to `timeout_s` for them to end (a bound, generous: on a
    loaded machine Ray's processes took over 20 s to go)."""
    deadline = time.monotonic() + timeout_s
    left = {pid for pid in pids if _alive(pid)}
    while left and time.monotonic() < deadline:
        time.sleep(0.2)
        left = {pid for pid in left if _alive(pid)}
    return left


def ray_cluster(cpus: int = 2) -> Iterator:
    """The body of a module-scoped fixture: a local cluster, shut down afterwards; fails the
    module if a process it started outlives it."""
    ray = pytest.importorskip("ray")
    from vilain_tamp.evaluation.ray_backend import start_local_cluster
    from vilain_tamp.models.throttle_ray import NAMESPACE

    os.environ.pop("RAY_ADDRESS", None)
    start_local_cluster(cpus, namespace=NAMESPACE, logging_level=logging.ERROR, log_to_driver=False)
    started = descendants(os.getpid())
    try:
        yield ray
    finally:
        started |= descendants(os.getpid())
        ray.shutdown()
        left = wait_gone(started)
        assert not left, f"Ray processes left behind: {sorted(left)}"
