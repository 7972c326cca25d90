"""The environment fingerprint (vilain_tamp.contract.environment): what it collects, that it reads
back what it writes, that a malformed one is refused naming the field, and which differences count."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

import vilain_tamp
from vilain_tamp.contract import EnvironmentFingerprint
from vilain_tamp.contract.environment import RESULT_FIELDS
from vilain_tamp.contract.environment_probe import current_environment

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"


def test_the_running_environment_is_collected_once_and_names_the_engines() -> None:
    environment = current_environment()
    assert current_environment() is environment  # cached per process
    assert environment.vilain_tamp == vilain_tamp.__version__
    assert environment.python == ".".join(map(str, sys.version_info[:3]))
    assert environment.mujoco and environment.ompl and environment.numpy and environment.up_fast_downward
    line = environment.describe()
    assert f"vilain-tamp {vilain_tamp.__version__}" in line and f"mujoco {environment.mujoco}" in line
    assert "\n" not in line


def test_collecting_imports_no_engine() -> None:
    """The versions come from metadata: MuJoCo, OMPL and the model client stay unloaded."""
    probe = ("import sys; from vilain_tamp.contract.environment_probe import current_environment; "
             "current_environment(); print(sorted(m for m in ('mujoco', 'ompl', 'openai', 'numpy', 'unified_planning')"
             " if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_the_git_commit_is_the_checkouts_when_the_package_runs_from_one() -> None:
    environment = current_environment()
    package = Path(vilain_tamp.__file__).resolve().parent
    head = subprocess.run(["git", "-C", str(package), "rev-parse", "HEAD"], capture_output=True, text=True)
    if head.returncode != 0:
        assert environment.git_commit is None and environment.git_dirty is None
    else:
        assert environment.git_commit == head.stdout.strip() and isinstance(environment.git_dirty, bool)


def test_a_fingerprint_reads_back_what_it_writes() -> None:
    environment = current_environment()
    data = json.loads(json.dumps(environment.to_dict()))
    assert data["version"] == 1 and data["mujoco"] == environment.mujoco
    assert EnvironmentFingerprint.from_dict(data) == environment
    bare = replace(environment, git_commit=None, git_dirty=None, cpu_count=None, openai=None)
    assert EnvironmentFingerprint.from_dict(bare.to_dict()) == bare


@pytest.mark.parametrize(("change", "message"), [
    (lambda d: {**d, "mujoco": 4}, "'mujoco' must be"),
    (lambda d: {**d, "mujoco": ""}, "'mujoco' must be"),
    (lambda d: {**d, "python": None}, "'python' must be"),
    (lambda d: {**d, "git_commit": "abc"}, "'git_commit' must be a commit's full hexadecimal hash"),
    (lambda d: {**d, "git_dirty": "no"}, "'git_dirty' must be true, false or null"),
    (lambda d: {**d, "cpu_count": 0}, "'cpu_count' must be a positive integer"),
    (lambda d: {**d, "cpu": "x\ny"}, "'cpu' must be"),
    (lambda d: {**d, "api_key": "sk-..."}, "unknown field 'api_key'"),
    (lambda d: {k: v for k, v in d.items() if k != "numpy"}, "missing field 'numpy'"),
    (lambda d: {**d, "version": 2}, "version must be 1"),
    (lambda d: [d], "expected an object"),
])
def test_a_malformed_fingerprint_is_refused_naming_what_is_wrong(change, message: str) -> None:
    with pytest.raises(ValueError, match=re.escape(message)):
        EnvironmentFingerprint.from_dict(change(current_environment().to_dict()))


def test_only_the_fields_that_decide_results_are_differences() -> None:
    before = replace(current_environment(), mujoco="4.1.0", git_commit="a" * 40, git_dirty=False)
    assert before.differences(replace(before, cpu="another CPU", platform="another OS", cpu_count=64)) == []
    changed = before.differences(replace(before, mujoco="4.2.0", git_dirty=True))
    assert [(d.field, d.before, d.now) for d in changed] == [
        ("git_dirty", "no local changes", "local changes in the code"), ("mujoco", "mujoco 4.1.0", "mujoco 4.2.0")]
    assert {"git_commit", "python", "mujoco", "ompl", "up_fast_downward", "openai"} <= set(RESULT_FIELDS)
    assert not {"platform", "machine", "cpu", "cpu_count"} & set(RESULT_FIELDS)


def test_a_fingerprint_holds_no_host_user_path_or_key() -> None:
    import getpass
    import os
    import socket

    data = current_environment().to_dict()
    assert not {name for name in data if any(word in name for word in ("host", "user", "key", "path", "env"))}
    private = {socket.gethostname(), getpass.getuser(), str(Path.home()), os.getcwd()}
    private |= {value for name, value in os.environ.items() if "KEY" in name or "TOKEN" in name}
    assert not private & {value for value in data.values() if isinstance(value, str)}


def test_every_benchmark_prints_the_environment() -> None:
    """Every benchmark script (one with a `main`, as `make bench` runs them; bench_mode.py is
    their shared helper) prints its environment."""
    scripts = sorted(path for path in BENCHMARKS.glob("*.py") if "\ndef main" in path.read_text())
    assert len(scripts) > 5
    line = 'print(f"environment: {current_environment().describe()}")'
    silent = [script.name for script in scripts if line not in script.read_text()]
    assert not silent, f"benchmarks that do not print their environment first: {silent}"
