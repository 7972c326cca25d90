"""The fresh-process pool: one process per task, and no child outlives the pool's owner.

The owner is a real process (a small script) that starts a pool and has its child sleep; the test
kills the owner with SIGKILL, as a killed sweep or a Ray actor killed on Ctrl-C is killed, and
checks that the fork server and the sleeping child end too.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from tests.support.ray_cluster import descendants, wait_gone

_OWNER = """
import sys, time
from vilain_tamp.workers import fresh_process_pool
pool = fresh_process_pool(2, 2, "json")
print(pool.submit(__import__("os").getpid).result() != pool.submit(__import__("os").getpid).result(), flush=True)
pool.submit(time.sleep, 600)
print("sleeping", flush=True)
time.sleep(600)
"""


def _environment() -> dict[str, str]:
    source = str(Path(__file__).resolve().parents[2] / "src")
    return {**os.environ, "PYTHONPATH": os.pathsep.join([source, os.environ.get("PYTHONPATH", "")])}


def test_each_task_gets_its_own_process_and_no_child_outlives_a_killed_owner() -> None:
    owner = subprocess.Popen([sys.executable, "-c", _OWNER], stdout=subprocess.PIPE, text=True, env=_environment())
    try:
        assert owner.stdout is not None
        assert owner.stdout.readline().strip() == "True"  # two tasks, two processes
        assert owner.stdout.readline().strip() == "sleeping"
        deadline = time.monotonic() + 60
        started = descendants(owner.pid, only_ray=False)
        while len(started) < 2 and time.monotonic() < deadline:  # the fork server and the sleeping child
            time.sleep(0.05)
            started = descendants(owner.pid, only_ray=False)
        assert len(started) >= 2, started
        os.kill(owner.pid, signal.SIGKILL)
        owner.wait(timeout=30)
    finally:
        if owner.poll() is None:
            owner.kill()
            owner.wait()
    assert not wait_gone(started), "a child of the pool outlived its killed owner"
