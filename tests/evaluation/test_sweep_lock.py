"""Sweeps that cannot collide: one sweep at a time on an --out, and torn lines repaired at resume.

The lock test runs two real `vilain-tamp eval` processes on one directory. The first is paused
(SIGSTOP) once it holds the lock, so the second certainly meets it; then the first finishes.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from tests.evaluation.conftest import line, run_eval, write_lines
from vilain_tamp.evaluation.results_file import LOCK_NAME, RESULTS_NAME, TORN_SUFFIX

ONE = ("--tasks", "pick_and_place", "--problems", "1", "--max-cp", "0", "--workers", "1")


def _eval_command(out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "vilain_tamp", "eval", *ONE, "--no-progress", "--out", str(out), *extra]


def _wait_for_lock(out: Path, process: subprocess.Popen, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    lock = out / LOCK_NAME
    while time.monotonic() < deadline and process.poll() is None:
        if lock.is_file() and lock.read_text().strip() == str(process.pid):
            return
        time.sleep(0.05)


def test_a_second_sweep_on_the_same_out_exits_2_naming_the_first(tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    env = {**os.environ, "MUJOCO_GL": "egl"}
    first = subprocess.Popen(_eval_command(out), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        _wait_for_lock(out, first)
        paused = first.poll() is None
        if paused:
            os.kill(first.pid, signal.SIGSTOP)
        try:
            second = subprocess.run(_eval_command(out, "--resume"), capture_output=True, text=True, env=env,
                                    timeout=300)
        finally:
            if paused:
                os.kill(first.pid, signal.SIGCONT)
        stdout, stderr = first.communicate(timeout=300)
    finally:
        if first.poll() is None:
            first.kill()
            first.wait()
    assert second.returncode == 2, (second.stdout, second.stderr)
    assert second.stderr.strip().splitlines() == [
        f"vilain-tamp eval: error: {out} is in use by another sweep (PID {first.pid}, lock file "
        f"{out / LOCK_NAME}): wait for it to finish, or choose another --out"]
    assert second.stdout == ""
    assert first.returncode == 0, stderr
    (kept,) = (out / RESULTS_NAME).read_text().splitlines()
    record = json.loads((out / json.loads(kept)["episode"]).read_text())
    assert record["success"] == json.loads(kept)["success"] and record["seed"] == json.loads(kept)["seed"]
    # The lock file stays behind naming a process that has ended: it does not block the next sweep.
    assert (out / LOCK_NAME).read_text().strip() == str(first.pid)
    third = subprocess.run(_eval_command(out, "--resume"), capture_output=True, text=True, env=env, timeout=300)
    assert third.returncode == 0 and "ran 0 of 1 episodes (1 already recorded)" in third.stdout, third.stderr


def test_a_torn_line_is_moved_aside_at_resume(tmp_path: Path, capsys) -> None:
    out = tmp_path / "torn"
    results = write_lines(out / RESULTS_NAME, [line(problem=1)])
    good = results.read_text()
    with results.open("a") as handle:
        handle.write('{"task": "pick_and_pl')  # the write a kill cut short
    code, stdout, err = run_eval(capsys, *ONE, "--resume", "--out", str(out))
    assert code == 0 and "ran 0 of 1 episodes (1 already recorded)" in stdout
    assert err.strip().splitlines() == [
        f"vilain-tamp eval: {results} line 2: not valid JSON (Unterminated string starting at, column 10); "
        f"moved to {results}{TORN_SUFFIX}"]
    assert results.read_text() == good  # clean again
    assert (out / f"{RESULTS_NAME}{TORN_SUFFIX}").read_text() == '{"task": "pick_and_pl\n'
    code, _, err = run_eval(capsys, "--report-only", "--out", str(out))
    assert code == 0 and err == ""  # no warning at every rebuild
    assert json.loads((out / "summary.json").read_text())["skipped_lines"] == []
