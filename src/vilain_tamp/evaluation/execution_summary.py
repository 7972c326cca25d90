"""Execution metrics of an `eval --execute` sweep, from the result lines' `execution` runs.

A row groups one task (or "overall") under one planning setting (method, interpreter, N_CP,max,
ICL), one execution mode and one disturbance setting. Its success rate is over the episodes whose
plan was verified and executed (`success_rate`), and over all trials of the row, an unverified
plan counting as a failed execution (`success_rate_all`). Adaptive rows also count the paired
comparison: in how many executed episodes open-loop execution failed under the same setting, and
in how many of those adaptive execution succeeded (`recovered`). Episodes the model endpoint
could not serve are left out, as in the planning rows.
"""

from __future__ import annotations

import statistics
from collections import Counter
from dataclasses import asdict, dataclass, field
from typing import Any, Iterable

from vilain_tamp.evaluation.keys import task_rank
from vilain_tamp.evaluation.result_line import ResultLine
from vilain_tamp.pipeline.failure_modes import MODEL_UNAVAILABLE

OVERALL = "overall"
DIGITS = 6
MODE_ORDER = {"adaptive": 0, "open-loop": 1}


@dataclass
class ExecutionRow:
    """Execution in physics of one task (or overall), planning setting, mode and disturbance."""

    task: str
    method: str
    interpreter: str
    max_cp: int
    icl: int
    mode: str  # "adaptive" or "open-loop"
    disturb: str  # the setting in --disturb syntax ("none" for no disturbance)
    kind: str | None  # the disturbance kind its size is of
    size: float
    n: int  # trials of the row
    executed: int  # of them, episodes whose verified plan was executed
    successes: int  # executions whose goal held on the physical end state without a failure
    success_rate: float  # successes / executed
    success_rate_all: float  # successes / n
    goal_reached_rate: float  # the goal held physically (failures noted or not) / executed
    replans_mean: float  # replans per execution
    replans_failed: int
    sim_time_mean_s: float  # simulated seconds per execution
    wall_time_mean_s: float  # wall seconds per execution
    failure_reasons: dict[str, int] = field(default_factory=dict)  # failed executions by their first failure
    errors: int = 0  # executions that raised (counted as failures)
    open_loop_failures: int | None = None  # adaptive rows: executed episodes where open loop failed here
    recovered: int | None = None  # adaptive rows: of those, the ones adaptive execution got right

    def group(self) -> tuple:
        return (self.method, self.interpreter, self.max_cp, self.icl, self.mode, self.disturb)

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        for name in ("open_loop_failures", "recovered"):
            if data[name] is None:
                del data[name]
        return data


def _runs(line: ResultLine) -> list[dict[str, Any]]:
    return list((line.execution or {}).get("runs") or [])


def execution_rows(lines: Iterable[ResultLine]) -> list[ExecutionRow]:
    """Task rows in benchmark order, then the overall rows; empty when no line has executions."""
    lines = [ln for ln in sorted(lines, key=lambda ln: ln.key.sort_key())
             if ln.execution is not None and ln.failure_kind != MODEL_UNAVAILABLE]
    if not lines:
        return []
    settings: dict[tuple, dict[str, Any]] = {}  # (mode, disturb) -> kind and size
    for line in lines:
        for run in _runs(line):
            settings.setdefault((run["mode"], run["disturb"]), {"kind": run.get("kind"), "size": run.get("size", 0.0)})
    for line in lines:
        for mode in (line.execution or {}).get("modes") or []:  # (never None: filtered above)
            for disturb in (line.execution or {}).get("disturb") or []:
                settings.setdefault((mode, disturb), _parsed(disturb))
    by_task: dict[tuple, list[ResultLine]] = {}
    for line in lines:
        for task in (line.key.task, OVERALL):
            by_task.setdefault((task, *line.key.setting()), []).append(line)
    rows = []
    for (task, *setting), members in by_task.items():
        for (mode, disturb), info in settings.items():
            rows.append(_row(task, tuple(setting), mode, disturb, info, members))
    rows.sort(key=lambda r: (r.task == OVERALL, task_rank(r.task), r.task, r.method, r.interpreter, r.max_cp, r.icl,
                             MODE_ORDER.get(r.mode, 9), r.mode, r.size, r.disturb))
    return [r for r in rows if r.n]


def _parsed(disturb: str) -> dict[str, Any]:
    """Kind and size of a setting no run shows (every plan of it unverified), from its text."""
    from vilain_tamp.errors import InputError
    from vilain_tamp.evaluation.execution_sweep import parse_disturb_sweep

    try:
        setting = parse_disturb_sweep(None if disturb == "none" else disturb)[0]
    except InputError:
        return {"kind": None, "size": 0.0}
    return {"kind": setting.kind, "size": setting.size}


def _find(line: ResultLine, mode: str, disturb: str) -> dict[str, Any] | None:
    return next((run for run in _runs(line) if run["mode"] == mode and run["disturb"] == disturb), None)


def _row(task: str, setting: tuple, mode: str, disturb: str, info: dict[str, Any],
         members: list[ResultLine]) -> ExecutionRow:
    method, interpreter, max_cp, icl = setting
    asked = [ln for ln in members if mode in ((ln.execution or {}).get("modes") or [])
             and disturb in ((ln.execution or {}).get("disturb") or [])]
    runs = [run for run in (_find(ln, mode, disturb) for ln in asked) if run is not None]
    successes = sum(1 for run in runs if run["success"])
    row = ExecutionRow(
        task=task, method=method, interpreter=interpreter, max_cp=max_cp, icl=icl, mode=mode, disturb=disturb,
        kind=info.get("kind"), size=float(info.get("size") or 0.0), n=len(asked), executed=len(runs),
        successes=successes, success_rate=_ratio(successes, len(runs)), success_rate_all=_ratio(successes, len(asked)),
        goal_reached_rate=_ratio(sum(1 for run in runs if run.get("goal_reached")), len(runs)),
        replans_mean=_mean(run.get("replans", 0) for run in runs),
        replans_failed=sum(int(run.get("replans_failed", 0)) for run in runs),
        sim_time_mean_s=_mean(run.get("sim_time_s", 0.0) for run in runs),
        wall_time_mean_s=_mean(run.get("wall_time_s", 0.0) for run in runs),
        failure_reasons=dict(sorted(Counter(_reason(run) for run in runs if not run["success"]).items())),
        errors=sum(1 for run in runs if run.get("error")),
    )
    if mode == "adaptive":
        pairs = [(run, _find(ln, "open-loop", disturb)) for ln in asked if (run := _find(ln, mode, disturb))]
        failed = [(a, o) for a, o in pairs if o is not None and not o["success"]]
        row.open_loop_failures = len(failed)
        row.recovered = sum(1 for a, _ in failed if a["success"])
    return row


def _reason(run: dict[str, Any]) -> str:
    if run.get("error"):
        return "error"
    failure = run.get("failure") or {}
    return str(failure.get("reason") or ("goal_not_reached" if not run.get("goal_reached") else "failed"))


def _ratio(part: int, whole: int) -> float:
    return round(part / whole, DIGITS) if whole else 0.0


def _mean(values: Iterable[float]) -> float:
    values = [float(v) for v in values]
    return round(statistics.fmean(values), DIGITS) if values else 0.0


__all__ = ["ExecutionRow", "execution_rows"]
