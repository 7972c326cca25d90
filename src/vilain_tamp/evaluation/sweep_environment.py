"""A sweep is run in one environment: DIR/environment.json says which, and a resume must match it.

Why: results pooled from two environments (another MuJoCo, another commit of the code) are not
one experiment. The sweep writes the driver's fingerprint (contract/environment.py) before its
first episode; `--resume` compares this process's with the recorded ones in the fields that
decide results (`RESULT_FIELDS`: the code and its git commit, Python, the engines and the model
client) and refuses, in one line naming what differs, unless told `allow_change`. Then the new
environment is added, so the file (and summary.json, and the report) lists every environment
the sweep's episodes ran in, in order of first use. An environment that differs only in the
platform or the CPU needs no permission, but is listed too: the report's times then come from
more than one machine.

The file: `{"version": 1, "environments": [fingerprint, ...]}`. A null entry stands for
episodes recorded before sweeps kept their environment (unknown); a sweep that has results but
no file reads as `[null]`. The file is input like any other: a malformed one is an InputError.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from vilain_tamp.contract.environment import EnvironmentFingerprint
from vilain_tamp.errors import InputError

ENVIRONMENT_NAME = "environment.json"
FILE_VERSION = 1
ALLOW_FLAG = "--allow-environment-change"

#: The environments of a sweep's episodes; None for episodes whose environment is unknown.
Environments = tuple[EnvironmentFingerprint | None, ...]


@dataclass(frozen=True)
class PinnedEnvironment:
    """What a (resumed) sweep runs in, and what to tell the user about it."""

    environments: Environments  # the sweep's, this one included, as written to environment.json
    note: str | None = None  # an environment added to a sweep that already had episodes


def read_environments(out: Path) -> Environments | None:
    """The environments recorded in out/environment.json; None when the sweep has no such file."""
    path = out / ENVIRONMENT_NAME
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except OSError as error:
        raise InputError(f"cannot read the sweep's environment: {error.strerror or error}", where=str(path)) from None
    except ValueError as error:
        raise InputError(f"not valid JSON ({error})", where=str(path)) from None
    if not isinstance(data, dict) or set(data) != {"version", "environments"} or data["version"] != FILE_VERSION:
        raise InputError(f"expected {{\"version\": {FILE_VERSION}, \"environments\": [...]}}", where=str(path))
    if not isinstance(data["environments"], list) or not data["environments"]:
        raise InputError("\"environments\" must be a non-empty list", where=str(path))
    try:
        return tuple(None if item is None else EnvironmentFingerprint.from_dict(item) for item in data["environments"])
    except ValueError as error:
        raise InputError(str(error), where=str(path)) from None


def sweep_environments(out: Path, has_results: bool) -> Environments:
    """The environments of the sweep in `out`: its file's, or unknown (`(None,)`) for a sweep with
    results from before the file existed, or none yet."""
    recorded = read_environments(out)
    if recorded is not None:
        return recorded
    return (None,) if has_results else ()


def write_environments(out: Path, environments: Environments) -> Path:
    path = out / ENVIRONMENT_NAME
    out.mkdir(parents=True, exist_ok=True)
    data = {"version": FILE_VERSION, "environments": [e.to_dict() if e is not None else None for e in environments]}
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    tmp.replace(path)
    return path


def pin_environment(out: Path, current: EnvironmentFingerprint, *, has_results: bool, will_run: bool,
                    allow_change: bool = False) -> PinnedEnvironment:
    """Check `current` against the sweep's recorded environments and record it (when episodes will run).

    A fresh sweep (no results yet) is pinned to `current`. A resumed one goes on when `current`
    matches one of its environments in every result field, else raises the one-line InputError
    unless `allow_change`.
    """
    if not has_results:
        if will_run:
            write_environments(out, (current,))
        return PinnedEnvironment((current,))
    recorded = sweep_environments(out, has_results)
    if current in recorded:
        return PinnedEnvironment(recorded)
    comparable = any(e is not None and not e.differences(current) for e in recorded)
    if not comparable and not allow_change:
        raise InputError(refusal(out, recorded[-1], current))
    environments = (*recorded, current)
    if will_run:
        write_environments(out, environments)
    else:
        environments = recorded  # nothing runs here, so nothing of this environment joins the sweep
    what = "another platform or CPU" if comparable else "a changed environment"
    note = (f"the sweep in {out} now holds episodes of {len(environments)} environments (resumed in {what}); "
            "summary.json lists them all") if will_run else None
    return PinnedEnvironment(environments, note)


def refusal(out: Path, recorded: EnvironmentFingerprint | None, current: EnvironmentFingerprint) -> str:
    """One line: what the sweep was run with, what this environment has, and how to go on anyway."""
    if recorded is None:
        return (f"the sweep in {out} does not record its environment (it was run before sweeps kept theirs); "
                f"pass {ALLOW_FLAG} to resume anyway")
    changes = recorded.differences(current)
    return (f"the sweep in {out} was run with {', '.join(c.before for c in changes)}, this environment has "
            f"{', '.join(c.now for c in changes)}; pass {ALLOW_FLAG} to resume anyway")
