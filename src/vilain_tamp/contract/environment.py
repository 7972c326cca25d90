"""The environment a record was made in: the code, Python, the machine and the engines' versions.

Why: a number is citable only if another machine can tell what produced it (docs/design.md
section 9). Every episode and execution record, every sweep's summary and report, the `run
--json` output and every benchmark name their environment with this one record. It holds no
secret and nothing personal: no host or user name, no path, no environment variable, no key.

Which fields say whether two results are comparable (`RESULT_FIELDS`): the code (vilain-tamp's
version, its git commit and whether the tree had local changes), Python, and the versions of the
engines that compute the results (MuJoCo, OMPL, Fast Downward's `up-fast-downward` build,
unified-planning, numpy) and of the model client (openai, which shapes every request). The
platform and the CPU are recorded but not compared: outcomes are fixed by the software and the
seed, and wall times differ between any two machines anyway (the report says so), so a sweep
may be resumed on another machine; its summary then lists both environments.

A record read from a file is untrusted input: `from_dict` checks every field and refuses
anything else with a ValueError naming the field. `environment_probe.py` collects the
fingerprint of the running process.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, fields
from typing import Any

__all__ = ["ENVIRONMENT_VERSION", "PACKAGES", "RESULT_FIELDS", "Difference", "EnvironmentFingerprint"]

ENVIRONMENT_VERSION = 1

#: The engines and the model client, by field, with the distribution name their version is read from.
PACKAGES: dict[str, str] = {
    "mujoco": "mujoco",
    "ompl": "ompl",
    "up_fast_downward": "up-fast-downward",
    "unified_planning": "unified-planning",
    "numpy": "numpy",
    "openai": "openai",
}

#: The fields that decide whether results of two environments may be pooled (resuming a sweep).
RESULT_FIELDS = ("vilain_tamp", "git_commit", "git_dirty", "python", "python_implementation", *PACKAGES)

_COMMIT = re.compile(r"[0-9a-f]{40}([0-9a-f]{24})?")  # SHA-1, or SHA-256 repositories
_MAX_TEXT = 200  # no field of a real environment is longer; a longer one is not a fingerprint
_SHORT_COMMIT = 12


@dataclass(frozen=True)
class Difference:
    """One result field in which two environments differ, as both phrase it."""

    field: str
    before: str  # "mujoco 4.1.0"
    now: str  # "mujoco 4.2.0"


@dataclass(frozen=True)
class EnvironmentFingerprint:
    """Where a record was made. A package that is not installed has the version None."""

    vilain_tamp: str  # the running package's version
    git_commit: str | None  # HEAD of the checkout the package runs from; None when it is not a checkout
    git_dirty: bool | None  # that checkout's package has uncommitted changes; None when it is not a checkout
    python: str  # "3.11.7"
    python_implementation: str  # "CPython"
    platform: str  # platform.platform(): the OS, its release and the architecture
    machine: str  # "x86_64"
    cpu: str  # the CPU's model name, as the OS says it
    cpu_count: int | None  # logical CPUs of the machine
    mujoco: str | None
    ompl: str | None
    up_fast_downward: str | None
    unified_planning: str | None
    numpy: str | None
    openai: str | None

    def to_dict(self) -> dict[str, Any]:
        return {"version": ENVIRONMENT_VERSION, **{f.name: getattr(self, f.name) for f in fields(self)}}

    @staticmethod
    def from_dict(data: Any) -> "EnvironmentFingerprint":
        """Read a fingerprint back from JSON, strictly: exactly the fields of this version."""
        if not isinstance(data, dict):
            raise ValueError(f"environment: expected an object, got {type(data).__name__}")
        if data.get("version") != ENVIRONMENT_VERSION:
            raise ValueError(f"environment: version must be {ENVIRONMENT_VERSION}, got {data.get('version')!r}")
        names = [f.name for f in fields(EnvironmentFingerprint)]
        unknown = sorted(set(data) - set(names) - {"version"})
        missing = [name for name in names if name not in data]
        if unknown or missing:
            said = [f"unknown field {unknown[0]!r}"] if unknown else []
            said += [f"missing field {missing[0]!r}"] if missing else []
            raise ValueError(f"environment: {' and '.join(said)}")
        for name in names:
            _check(name, data[name])
        return EnvironmentFingerprint(**{name: data[name] for name in names})

    def differences(self, other: "EnvironmentFingerprint") -> list[Difference]:
        """The result fields (RESULT_FIELDS) in which `other`, the later environment, differs from this one."""
        return [Difference(name, _phrase(name, getattr(self, name)), _phrase(name, getattr(other, name)))
                for name in RESULT_FIELDS if getattr(self, name) != getattr(other, name)]

    def describe(self) -> str:
        """One line for a person: the code, Python, the machine, then the engines."""
        if self.git_commit is None:
            code = "not a git checkout"
        else:
            code = f"git {self.git_commit[:_SHORT_COMMIT]}" + (", local changes" if self.git_dirty else "")
        cpus = f" ×{self.cpu_count}" if self.cpu_count else ""
        engines = ", ".join(f"{dist} {getattr(self, name) or 'not installed'}" for name, dist in PACKAGES.items())
        return (f"vilain-tamp {self.vilain_tamp} ({code}), {self.python_implementation} {self.python}, "
                f"{self.platform}, {self.cpu}{cpus}; {engines}")


def _check(name: str, value: Any) -> None:
    """One field of a fingerprint read from a file: its type, and its form where it has one."""
    nullable = name in ("git_commit", "git_dirty", "cpu_count", *PACKAGES)
    if value is None and nullable:
        return
    if name == "git_dirty":
        ok = isinstance(value, bool)
        expected = "true, false or null"
    elif name == "cpu_count":
        ok = isinstance(value, int) and not isinstance(value, bool) and value > 0
        expected = "a positive integer or null"
    elif name == "git_commit":
        ok = isinstance(value, str) and _COMMIT.fullmatch(value) is not None
        expected = "a commit's full hexadecimal hash or null"
    else:
        ok = isinstance(value, str) and 0 < len(value) <= _MAX_TEXT and value.isprintable()
        expected = f"a non-empty line of text of at most {_MAX_TEXT} characters" + (" or null" if nullable else "")
    if not ok:
        shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
        raise ValueError(f"environment: {name!r} must be {expected}, got {shown}")


def _phrase(name: str, value: Any) -> str:
    """A field's value as a refusal names it: 'mujoco 4.1.0', 'git commit 9351e6cfa9a7', 'Python 3.11.7'."""
    if name == "git_dirty":
        return {True: "local changes in the code", False: "no local changes",
                None: "code not from a git checkout"}[value]
    if name == "git_commit":
        return f"git commit {value[:_SHORT_COMMIT]}" if value else "no git commit"
    label = {"vilain_tamp": "vilain-tamp", "python": "Python", "python_implementation": "Python implementation",
             **PACKAGES}[name]
    return f"{label} {value if value is not None else 'not installed'}"
