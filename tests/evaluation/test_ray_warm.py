"""Warm Ray workers (the default): the records equal fresh-process runs, and nothing outlives a sweep.

Four episodes (pick_and_place and slice_food problems 1 and 2, N_CP,max 0) run on the local
runner, on one warm actor (`--workers 1`: every episode through the same actor and fork server,
so anything one episode left behind would change the next) and on fresh Ray workers; every record
must be the same but for its measured times (evaluation/same_records.py). The Ray sweeps join this
module's cluster (127.0.0.1 only) from this process.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.evaluation.conftest import run_eval
from tests.support.ray_cluster import descendants, wait_gone
from vilain_tamp.evaluation.results_file import RESULTS_NAME
from vilain_tamp.evaluation.same_records import record_differences

SWEEP = ("--tasks", "pick_and_place,slice_food", "--problems", "1,2", "--max-cp", "0")
EPISODES = 4


@pytest.fixture(scope="module")
def ray():
    from tests.support.ray_cluster import ray_cluster

    yield from ray_cluster(cpus=2)


@pytest.fixture(scope="module")
def local(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from vilain_tamp.cli import main

    out = tmp_path_factory.mktemp("local")
    assert main(["eval", *SWEEP, "--workers", "2", "--no-progress", "--out", str(out)]) == 0
    return out


def _fork_servers_under_ray() -> set[int]:
    """The fork servers started by Ray workers of this test's cluster (a warm actor's), by pid."""
    found = set()
    for pid in descendants(os.getpid(), only_ray=False):
        try:
            command = Path(f"/proc/{pid}/cmdline").read_bytes()
            parent = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[1]
            parent_command = Path(f"/proc/{parent}/cmdline").read_bytes()
        except (OSError, IndexError):
            continue
        if b"multiprocessing.forkserver" in command and parent_command.startswith(b"ray::"):
            found.add(pid)
    return found


def test_warm_and_fresh_ray_workers_record_what_the_local_runner_records(ray, local: Path, tmp_path: Path,
                                                                         capsys) -> None:
    for how, workers in (("warm", "1"), ("fresh", "2")):
        out = tmp_path / how
        code, stdout, err = run_eval(capsys, *SWEEP, "--backend", "ray", "--ray-workers", how, "--workers", workers,
                                     "--out", str(out))
        assert code == 0, err
        assert f"ran {EPISODES} of {EPISODES} episodes (0 already recorded) on Ray" in stdout
        assert record_differences(local, out) == [], how
    assert not wait_gone(_fork_servers_under_ray()), "a warm actor's fork server outlived its sweep"


def test_a_killed_driver_leaves_no_warm_actor_fork_server_or_episode_running(ray, tmp_path: Path) -> None:
    out = tmp_path / "killed"
    env = {**{k: v for k, v in os.environ.items() if k not in ("RAY_ADDRESS", "OPENAI_BASE_URL")}, "MUJOCO_GL": "egl"}
    command = [sys.executable, "-m", "vilain_tamp", "eval", "--tasks", "slice_food", "--problems", "1,2,3,4",
               "--max-cp", "0", "--backend", "ray", "--address", ray.get_runtime_context().gcs_address,
               "--workers", "2", "--no-progress", "--out", str(out)]
    driver = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env,
                              start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and driver.poll() is None:
            if (out / RESULTS_NAME).is_file() and (out / RESULTS_NAME).read_text().count("\n") >= 1:
                break
            time.sleep(0.02)
        assert driver.poll() is None, driver.stderr.read() if driver.stderr else ""
        servers = _fork_servers_under_ray()
        assert servers, "the warm actors started no fork server"
        episodes = {pid for server in servers for pid in descendants(server, only_ray=False)}
        os.kill(driver.pid, signal.SIGKILL)  # mid-sweep: episodes in flight in forked children
        driver.wait(timeout=30)
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()
    assert not wait_gone(servers | episodes), "a fork server or an episode outlived the killed driver"


def test_ray_workers_needs_the_ray_backend(tmp_path: Path, capsys) -> None:
    code, _, err = run_eval(capsys, *SWEEP, "--ray-workers", "fresh", "--out", str(tmp_path / "a"))
    assert code == 2
    assert err.strip() == ("vilain-tamp eval: error: --ray-workers says how Ray runs the episodes: it needs "
                           "--backend ray")
    assert not (tmp_path / "a").exists()
