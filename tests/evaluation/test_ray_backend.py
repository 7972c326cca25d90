"""`eval --backend ray`: the same sweep gives the local runner's results, a killed driver resumes
without losing or repeating an episode, and nothing secret is sent to a worker.

The sweep is pick_and_place problems 1 and 8 at N_CP,max 0 and 3 (problem 8 needs a corrective
round), with a short motion budget. The local reference runs in process; the Ray sweep runs
through the real CLI in a subprocess that starts its own cluster (on 127.0.0.1) and must leave no
process behind; the killed driver joins this module's cluster by its address, and the resume runs
in process on that cluster. summary.json is compared byte for byte except its wall times.
"""

from __future__ import annotations

import json
import os
import pickle
import re
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest

from tests.evaluation.conftest import run_eval
from tests.support.ray_cluster import wait_gone
from vilain_tamp.evaluation.results_file import RESULTS_NAME

SWEEP = ("--tasks", "pick_and_place", "--problems", "1,8", "--max-cp", "0,3")
EPISODES = 4
_WALL_TIMES = re.compile(r'"(time_mean_s|time_sd_s|latency_s)": [-+0-9.eE]+')


def _summary_bytes(out: Path) -> str:
    """summary.json as written, its wall-time values masked (they differ between any two runs)."""
    return _WALL_TIMES.sub(r'"\1": "<wall time>"', (out / "summary.json").read_text(encoding="utf-8"))


def _lines(out: Path) -> list[dict]:
    lines = [json.loads(text) for text in (out / RESULTS_NAME).read_text(encoding="utf-8").splitlines()]
    for line in lines:
        line.pop("time")
    return lines


def _by_key(lines: list[dict]) -> dict:
    return {(line["problem"], line["max_cp"]): line for line in lines}


def _environment() -> dict[str, str]:
    drop = {"RAY_ADDRESS", "OPENAI_API_KEY", "OPENAI_BASE_URL"}
    return {**{k: v for k, v in os.environ.items() if k not in drop}, "MUJOCO_GL": "egl"}


def _command(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "vilain_tamp", "eval", *SWEEP, "--no-progress", "--out", str(out), *extra]


def _session(sid: int) -> set[int]:
    """The living processes of session `sid` (a subprocess started in a new session, and all it started)."""
    found = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rpartition(")")[2].split()
            except OSError:
                continue
            if int(fields[3]) == sid and fields[0] != "Z":
                found.add(int(entry.name))
    return found


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The sweep on the local backend."""
    from vilain_tamp.cli import main

    out = tmp_path_factory.mktemp("local")
    assert main(["eval", *SWEEP, "--workers", "2", "--no-progress", "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def ray():
    from tests.support.ray_cluster import ray_cluster

    yield from ray_cluster(cpus=2)


def test_the_same_sweep_on_a_local_ray_cluster_gives_the_same_summary(reference: Path, tmp_path: Path) -> None:
    pytest.importorskip("ray")
    out = tmp_path / "ray"
    run = subprocess.Popen(_command(out, "--backend", "ray", "--workers", "2"), stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True, env=_environment(), start_new_session=True)
    try:
        stdout, stderr = run.communicate(timeout=240)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    assert run.returncode == 0, stderr
    assert f"ran {EPISODES} of {EPISODES} episodes (0 already recorded) on Ray (a local cluster of 2 CPUs)" in stdout
    assert _summary_bytes(out) == _summary_bytes(reference)
    assert _by_key(_lines(out)) == _by_key(_lines(reference))
    for line in _lines(out):  # the verified trajectories are the same, to the byte
        record = json.loads((out / line["episode"]).read_text())
        if record.get("trajectories_file"):
            name = record["trajectories_file"]
            assert (out / "episodes" / name).read_bytes() == (reference / "episodes" / name).read_bytes()
    assert not wait_gone(_session(run.pid)), "the sweep's Ray cluster left processes behind"


def test_a_killed_ray_driver_resumes_without_losing_or_repeating_an_episode(ray, reference: Path, tmp_path: Path,
                                                                            capsys) -> None:
    out = tmp_path / "killed"
    results = out / RESULTS_NAME
    address = ray.get_runtime_context().gcs_address
    driver = subprocess.Popen(_command(out, "--backend", "ray", "--address", address, "--workers", "1"),
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=_environment(),
                              start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and driver.poll() is None:
            if results.is_file() and results.read_text().count("\n") >= 1:
                break
            time.sleep(0.02)
        assert driver.poll() is None, driver.stderr.read()
        os.kill(driver.pid, signal.SIGKILL)  # mid-sweep: one episode recorded, the next in flight
        driver.wait(timeout=30)
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()
    done = results.read_text().count("\n")
    assert 1 <= done < EPISODES
    assert not wait_gone(_session(driver.pid))

    code, stdout, err = run_eval(capsys, *SWEEP, "--backend", "ray", "--resume", "--out", str(out))
    assert code == 0, err
    assert f"ran {EPISODES - done} of {EPISODES} episodes ({done} already recorded) on Ray" in stdout
    lines = _lines(out)
    assert len(lines) == EPISODES and len(_by_key(lines)) == EPISODES  # each episode once
    assert _by_key(lines) == _by_key(_lines(reference))
    assert _summary_bytes(out) == _summary_bytes(reference)


def test_address_needs_the_ray_backend_and_a_cluster_address(tmp_path: Path, capsys) -> None:
    code, _, err = run_eval(capsys, *SWEEP, "--address", "auto", "--out", str(tmp_path / "a"))
    assert code == 2
    assert err.strip().splitlines() == ["vilain-tamp eval: error: --address is the Ray cluster to run on: it needs "
                                        "--backend ray"]
    code, _, err = run_eval(capsys, *SWEEP, "--backend", "ray", "--address", "no cluster", "--out",
                            str(tmp_path / "b"))
    assert code == 2 and "is not a Ray cluster address (auto, HOST:PORT or ray://HOST:PORT)" in err
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


def test_without_ray_installed_the_backend_says_how_to_install_it(tmp_path: Path, capsys, monkeypatch) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "ray" else real(name, *a))
    code, _, err = run_eval(capsys, *SWEEP, "--backend", "ray", "--out", str(tmp_path / "c"))
    assert code == 2
    assert err.strip() == ("vilain-tamp eval: error: --backend ray needs Ray, which is not installed: "
                           "pip install 'vilain-tamp[ray]'")
    assert not (tmp_path / "c").exists()


def test_what_a_worker_is_sent_holds_no_api_key(tmp_path: Path, monkeypatch) -> None:
    cloudpickle = pytest.importorskip("ray.cloudpickle")

    from vilain_tamp.evaluation import SweepGrid, expand
    from vilain_tamp.evaluation.ray_backend import limits_place, task_job
    from vilain_tamp.evaluation.ray_task import TaskContext, forwarded_environ
    from vilain_tamp.pipeline.methods import MethodSettings

    secret = "sk-never-leaves-the-node-0123456789"
    monkeypatch.setenv("VT_TEST_KEY", secret)
    monkeypatch.setenv("OPENAI_API_KEY", secret)
    monkeypatch.setenv("OPENAI_BASE_URL", "http://127.0.0.1:9/v1")
    settings = MethodSettings(interpreter="vilain", model_flags={"api_key_env": "VT_TEST_KEY", "max_concurrent": 2},
                              limits_dir=str(tmp_path / ".limits"))
    (job,) = expand(SweepGrid(tasks=("pick_and_place",), settings=(settings,), max_cps=(0,), icls=(0,),
                              problems=(1,)))
    assert secret.encode() not in pickle.dumps(job)  # what the local runner sends its processes
    place = limits_place(tmp_path)
    sent = (task_job(job, place), TaskContext(forwarded_environ(), "node", "fingerprint"))
    assert sent[0].settings.limits_dir == place.text() and sent[0].settings.model_flags["api_key_env"] == "VT_TEST_KEY"
    assert sent[1].environ == {"OPENAI_BASE_URL": "http://127.0.0.1:9/v1"}
    assert secret.encode() not in cloudpickle.dumps(sent)  # what a Ray task is sent
    rules = MethodSettings()
    (plain,) = expand(SweepGrid(tasks=("pick_and_place",), settings=(rules,), max_cps=(0,), icls=(0,), problems=(1,)))
    assert task_job(plain, place) is plain  # an episode without a model has no limits to share
    monkeypatch.delenv("OPENAI_BASE_URL")  # unset on the driver: unset on every worker too
    assert forwarded_environ() == {"OPENAI_BASE_URL": None}


def test_a_cluster_address_with_nothing_there_is_one_line(tmp_path: Path) -> None:
    # its own process: a test process another test connected to Ray keeps that connection
    env = {k: v for k, v in _environment().items() if k != "RAY_ADDRESS"}
    run = subprocess.run(_command(tmp_path / "d", "--backend", "ray", "--address", "127.0.0.1:9"), capture_output=True,
                         text=True, env=env, timeout=120)
    assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert "--address 127.0.0.1:9: cannot join a Ray cluster there" in run.stderr


def test_a_worker_refuses_a_job_its_machine_cannot_run_as_the_driver_would(ray, tmp_path: Path) -> None:
    from vilain_tamp.evaluation import SweepGrid, expand
    from vilain_tamp.evaluation.ray_task import TaskContext, code_fingerprint, run_episode
    from vilain_tamp.pipeline.methods import MethodSettings

    (job,) = expand(SweepGrid(tasks=("pick_and_place",), settings=(MethodSettings(),), max_cps=(0,), icls=(0,),
                              problems=(1,)))
    elsewhere = TaskContext({}, driver_node="another-node", code="0" * 16)  # as if on a node the driver is not on
    outcome = run_episode(job, elsewhere)
    assert outcome.record is None and "runs another vilain-tamp than the driver" in outcome.error
    assert code_fingerprint() == code_fingerprint() != "0" * 16
    missing = replace(job, benchmark=str(tmp_path / "not-mounted-here"))
    outcome = run_episode(missing, TaskContext())
    assert outcome.record is None and outcome.error.startswith(f"--benchmark {tmp_path / 'not-mounted-here'} is not "
                                                               "readable on ")
