"""The fingerprint of the running process: collected once, cheaply, and never failing.

Versions come from the installed distributions' metadata (`importlib.metadata`), so nothing is
imported to learn its version: MuJoCo, OMPL or the model client stay unloaded where they are not
needed. vilain-tamp's own version is the running package's `__version__` (an editable install's
metadata can lag behind the code). The git commit is that of the checkout the package runs from,
if it runs from one in which it is tracked (an installed copy inside some other repository is
not a checkout of it); "dirty" means uncommitted changes (or new files) under the package
directory, the code that ran. Anything that cannot be found is None, never an error: git missing,
no checkout, an unreadable /proc.

The result is cached per process. A sweep's fork server collects it on start (evaluation/worker.py
imports this warm), so every episode's fresh child inherits it at no cost; it then names the code
the fork server loaded, which is the code the child runs.
"""

from __future__ import annotations

import functools
import os
import platform
import subprocess
from importlib import metadata
from pathlib import Path

import vilain_tamp
from vilain_tamp.contract.environment import PACKAGES, EnvironmentFingerprint

__all__ = ["current_environment"]

GIT_TIMEOUT_S = 5.0


@functools.cache
def current_environment() -> EnvironmentFingerprint:
    """This process's environment (computed on the first call, then the same object)."""
    commit, dirty = _git_state(Path(vilain_tamp.__file__).resolve().parent)
    return EnvironmentFingerprint(
        vilain_tamp=vilain_tamp.__version__, git_commit=commit, git_dirty=dirty,
        python=platform.python_version(), python_implementation=platform.python_implementation(),
        platform=platform.platform(), machine=platform.machine() or "unknown", cpu=_cpu_model(),
        cpu_count=os.cpu_count(), **{name: _version(dist) for name, dist in PACKAGES.items()})


def _version(distribution: str) -> str | None:
    """The installed version, read from the metadata's header line (`metadata.version` parses the
    whole file as e-mail, about four times as slow)."""
    try:
        found = metadata.distribution(distribution)
        text = found.read_text("METADATA") or found.read_text("PKG-INFO") or ""
        for line in text.split("\n\n", 1)[0].splitlines():
            if line.startswith("Version:"):
                return line.partition(":")[2].strip() or None
        return found.version
    except Exception:  # noqa: BLE001 - not installed, or broken metadata: no version, never a failure
        return None


def _git(directory: Path, *args: str) -> str | None:
    """`git -C directory ARGS`'s output, or None when git is missing, fails or hangs."""
    env = {**os.environ, "GIT_OPTIONAL_LOCKS": "0", "LC_ALL": "C"}  # never take the index lock of a checkout
    try:
        done = subprocess.run(["git", "-C", str(directory), *args], capture_output=True, text=True,
                              stdin=subprocess.DEVNULL, timeout=GIT_TIMEOUT_S, env=env, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout if done.returncode == 0 else None


def _git_state(package: Path) -> tuple[str | None, bool | None]:
    """(HEAD's commit, uncommitted changes under the package) when the package is a tracked part of a
    checkout, else (None, None)."""
    if _git(package, "ls-files", "--error-unmatch", "--", "__init__.py") is None:
        return None, None
    status = _git(package, "status", "--porcelain=v2", "--branch", "--", ".")  # HEAD and the changes at once
    if status is None:
        return None, None
    lines = status.splitlines()
    heads = [line.split()[2] for line in lines if line.startswith("# branch.oid ")]
    if not heads or heads[0] == "(initial)":  # a repository without a commit yet
        return None, None
    return heads[0], any(not line.startswith("#") for line in lines)


def _cpu_model() -> str:
    """The CPU's model name: Linux's /proc/cpuinfo, else what `platform` knows, else the architecture."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8", errors="replace") as info:
            for line in info:
                key, _, value = line.partition(":")
                if key.strip() in ("model name", "Model", "Hardware") and value.strip():
                    return " ".join(value.split())
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"
