"""requirements.lock is what `make` installs: it must satisfy pyproject.toml, and .venv must be it.

The environment check is skipped in `make test-latest` (VILAIN_ENVIRONMENT=latest), whose point is
to run the suite on releases newer than the lock.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _lock_check():
    spec = importlib.util.spec_from_file_location("lock_check", ROOT / "scripts" / "lock_check.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules.setdefault("lock_check", module)  # its dataclass looks its module up by name
    spec.loader.exec_module(module)
    return module


def test_the_lock_satisfies_pyproject() -> None:
    check = _lock_check()
    assert check.lock_disagreements(check.read_lock()) == []


def test_the_lock_pins_the_engines_exactly() -> None:
    pins = _lock_check().read_lock()
    for name in ("mujoco", "ompl", "up-fast-downward", "unified-planning", "numpy", "openai"):
        assert pins[name].version and pins[name].hashes > 0, name


def test_a_lock_outside_pyproject_is_reported(tmp_path: Path) -> None:
    check = _lock_check()
    text = (ROOT / "requirements.lock").read_text()
    mujoco = check.read_lock()["mujoco"].version
    lock = tmp_path / "requirements.lock"
    lock.write_text(text.replace(f"mujoco=={mujoco} ", "mujoco==2.0.0 "))
    assert any("mujoco==2.0.0, outside" in line for line in check.lock_disagreements(check.read_lock(lock)))
    lock.write_text(text.replace(f"mujoco=={mujoco} ", "mujoco>=4 "))
    with pytest.raises(ValueError, match=r"requirements.lock:\d+: expected NAME==VERSION"):
        check.read_lock(lock)
    lock.write_text("    --hash=sha256:00\nnumpy==2.0.1\n")
    with pytest.raises(ValueError, match="a hash before any pin"):
        check.read_lock(lock)
    lock.write_text("numpy==2.0.0 \\\n    --hash=sha256:00\nnumpy==2.0.1\n")
    with pytest.raises(ValueError, match="pinned twice"):
        check.read_lock(lock)


def test_a_pin_without_hashes_is_reported(tmp_path: Path) -> None:
    check = _lock_check()
    lock = tmp_path / "requirements.lock"
    lock.write_text("numpy==2.4.6\n")
    assert "numpy==2.4.6 has no hash" in check.lock_disagreements(check.read_lock(lock))


@pytest.mark.skipif(os.environ.get("VILAIN_ENVIRONMENT") == "latest", reason="make test-latest runs newer releases on purpose")
def test_the_environment_is_the_lock() -> None:
    check = _lock_check()
    assert check.installed_differences(check.read_lock()) == []
