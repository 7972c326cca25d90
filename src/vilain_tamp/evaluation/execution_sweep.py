"""`eval --execute`: which executions follow each verified plan, run in the episode's worker.

After planning, an episode whose plan is verified is executed in MuJoCo physics from its stored
trajectories once per execution mode (`adaptive`: (A) groups replanned from the observed state;
`open-loop`: the plan as verified) and per disturbance setting. `--disturb` takes the execution
command's KIND=VALUE,... syntax, and one kind may list several sizes, `slice_shift=0,0.02,0.04`,
which makes one setting per size (the x axis of the report's figure). Every execution of an
episode is seeded with the episode's seed, so the two modes meet the same draws (the same slice
displacement) and a rerun gives the same results. The line keeps a compact run per execution;
the full execution records go to a file beside the episode record.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from typing import Any, Sequence

from vilain_tamp.errors import InputError

MODES = ("adaptive", "open-loop")
EXECUTIONS_SUFFIX = ".executions.json"


@dataclass(frozen=True)
class DisturbSetting:
    """One disturbance setting: its canonical `--disturb` text, and its size on the swept kind."""

    text: str  # "slice_shift=0.04", "none", ...
    kind: str | None  # the kind the sweep varies (or the setting's first sized kind); None: no disturbance
    size: float  # that kind's value in this setting


@dataclass(frozen=True)
class ExecutionSweep:
    """The executions after each verified plan: every mode under every disturbance setting."""

    modes: tuple[str, ...] = MODES
    settings: tuple[DisturbSetting, ...] = (DisturbSetting("none", None, 0.0),)

    def requested(self) -> dict[str, Any]:
        """What a result line records as asked for (a resume must ask for the same)."""
        return {"modes": list(self.modes), "disturb": [s.text for s in self.settings]}


def parse_modes(text: str) -> tuple[str, ...]:
    """`adaptive,open-loop` (either order, either alone); InputError names a wrong one."""
    names = tuple(dict.fromkeys(part.strip().lower().replace("_", "-") for part in text.split(",") if part.strip()))
    names = tuple("open-loop" if name in ("open", "openloop") else name for name in names)
    if not names:
        raise InputError("name at least one of adaptive, open-loop", where="--execution-modes")
    for name in names:
        if name not in MODES:
            raise InputError(f"unknown mode '{name}' (choose from {', '.join(MODES)})", where="--execution-modes")
    return tuple(mode for mode in MODES if mode in names)


def parse_disturb_sweep(text: str | None) -> tuple[DisturbSetting, ...]:
    """The settings of `--disturb`: a value without a kind continues the kind before it."""
    from vilain_tamp.execution.disturb import FLOAT_KINDS, canonical_kind, parse_disturbances

    groups: list[tuple[str, list[str]]] = []
    for part in (text or "").split(","):
        part = part.strip()
        if not part:
            continue
        key, sep, value = part.partition("=")
        if sep:
            groups.append((canonical_kind(key), [value.strip()]))
        elif groups and groups[-1][0] in FLOAT_KINDS:
            groups[-1][1].append(part)
        else:
            raise InputError(f"expected KIND=VALUE or another size of the kind before it, got {part!r}",
                             where="--disturb")
    swept = [kind for kind, values in groups if len(values) > 1]
    if len(swept) > 1:
        raise InputError(f"only one kind may list several sizes, got {', '.join(swept)}", where="--disturb")
    if not groups:
        return (DisturbSetting("none", None, 0.0),)
    kind = swept[0] if swept else next((k for k, v in groups if k in FLOAT_KINDS), None)
    sizes = dict(groups).get(kind, ["0"]) if kind else ["0"]
    settings: list[DisturbSetting] = []
    for size in sizes:
        parts = [f"{k}={size if k == kind else values[0]}" for k, values in groups]
        disturbances = parse_disturbances(",".join(parts))
        amount = float(getattr(disturbances, kind)) if kind else 0.0
        setting = DisturbSetting(disturbances.text(), kind, amount)
        if any(s.text == setting.text for s in settings):
            raise InputError(f"size {size} of {kind} is listed twice", where="--disturb")
        settings.append(setting)
    return tuple(settings)


def _run(record: Any, mode: str, setting: DisturbSetting) -> dict[str, Any]:
    """The compact summary of one execution record, as results.jsonl keeps it."""
    failure = record.failures[0] if record.failures else None
    return {
        "mode": mode, "disturb": setting.text, "kind": setting.kind, "size": setting.size,
        "success": bool(record.success),
        "goal_reached": all(g["holds"] is not False for g in record.goal),
        "replans": len(record.replans), "replans_failed": sum(1 for r in record.replans if not r.success),
        "stopped_at": record.stopped_at,
        "failure": None if failure is None else {"reason": failure.reason, "action": failure.action,
                                                 "position": failure.position, "expected": failure.expected,
                                                 "observed": failure.observed},
        "sim_time_s": float(record.sim_time_s), "wall_time_s": float(record.wall_time_s), "error": None,
    }


def _error_run(mode: str, setting: DisturbSetting, error: BaseException, wall_s: float) -> dict[str, Any]:
    where = traceback.extract_tb(error.__traceback__)[-1] if error.__traceback__ else None
    at = f" (at {where.filename.rsplit('/', 1)[-1]}:{where.lineno})" if where else ""
    message = " ".join(str(error).split()) or type(error).__name__
    return {"mode": mode, "disturb": setting.text, "kind": setting.kind, "size": setting.size, "success": False,
            "goal_reached": False, "replans": 0, "replans_failed": 0, "stopped_at": None, "failure": None,
            "sim_time_s": 0.0, "wall_time_s": round(wall_s, 4), "error": f"{type(error).__name__}: {message}{at}"}


def execute_verified(sweep: ExecutionSweep, solution: dict[str, Any] | None, scene: Any, goal: Sequence[Any],
                     seed: int, cache: Any = None) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Execute a verified solution document once per mode and setting; (compact runs, full records).
    Nothing is executed without a solution; an execution that raises is a run with its `error`."""
    if solution is None:
        return [], []
    from vilain_tamp.execution.disturb import parse_disturbances
    from vilain_tamp.execution.executor import ExecutionSettings, Executor
    from vilain_tamp.pipeline.solution import read_solution

    plan = read_solution(solution)
    runs: list[dict[str, Any]] = []
    full: list[dict[str, Any]] = []
    executor = None
    for setting in sweep.settings:
        for mode in sweep.modes:
            began = time.perf_counter()
            try:
                executor = executor or Executor(scene, cache=cache)
                settings = ExecutionSettings(adaptive=mode == "adaptive", seed=seed,
                                             disturb=parse_disturbances(setting.text))
                record = executor.run(plan.plan, plan.segments, goal, settings)
            except Exception as error:  # noqa: BLE001 - one failed execution is data, the sweep goes on
                runs.append(_error_run(mode, setting, error, time.perf_counter() - began))
                full.append({"mode": mode, "disturb": setting.text, "error": runs[-1]["error"]})
                continue
            runs.append(_run(record, mode, setting))
            full.append({"mode": mode, "disturb": setting.text, **record.to_dict()})
    return runs, full


__all__ = ["MODES", "EXECUTIONS_SUFFIX", "DisturbSetting", "ExecutionSweep", "parse_modes", "parse_disturb_sweep",
           "execute_verified"]
