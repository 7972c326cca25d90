"""Metrics of a sweep (the paper's Section V), one row per task and setting, from result lines.

A row groups the trials of one task under one (method, interpreter, N_CP,max, ICL) setting:
success rate, mean task- and motion-planning attempts (#TP, #MP), planning time mean and SD,
failure modes as rates over all trials of the row (so successes and the four modes add up to
one), mean problem-generation quality against the ground truth, and model usage totals. An
"overall" row per setting pools the trials of every task. Lines are sorted by key first, so
the numbers do not depend on the order episodes finished in.

Episodes the model endpoint could not serve (outcome `model_unavailable`, the failure kind of
their last attempt) say nothing about the method: they are counted in `model_unavailable` and left
out of every other number of the row but the model usage, so `n` is the number of trials really
evaluated. (Lines written before that outcome existed keep their old reading: a model error there
is a task-planning failure with `error` set.) A sweep with `--execute` also has execution rows
(evaluation/execution_summary.py), under "execution" in summary.json.

A model study (several models in one sweep) groups by the model too: every row of a model-driven
setting names its `model`, and the models never pool. `model_usage` of a row holds its calls and
tokens (spent ones too); with a price table (evaluation/prices.py) also their `cost`. summary.json
ends with the whole sweep's usage (and cost) under "model_usage". Under "labels" it has the rows of
success per feasibility label (evaluation/label_summary.py), where an infeasible problem counts as
answered correctly when the system reports it infeasible. Under "environments" it lists the
environments the sweep's episodes ran in (evaluation/sweep_environment.py): one, unless a resume
was allowed to change it; null for episodes from before sweeps recorded theirs. `instruction_reading` counts how the
instructions were read (right, refused, wrong: a wrong goal accepted, counted apart from a refusal),
and `paraphrase_reading` the same over the paraphrased wordings (pipeline/reading.py).
"""

from __future__ import annotations

import json
import statistics
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Iterable

from vilain_tamp.contract.environment import EnvironmentFingerprint
from vilain_tamp.evaluation.execution_summary import ExecutionRow, execution_rows
from vilain_tamp.evaluation.keys import task_rank
from vilain_tamp.evaluation.label_summary import LabelRow, label_rows, model_unavailable
from vilain_tamp.evaluation.prices import Prices, cost_of
from vilain_tamp.evaluation.repairs import RepairRow, repair_rows
from vilain_tamp.evaluation.result_line import QUALITY_PARTS, QUALITY_SCORES, ResultLine
from vilain_tamp.pipeline.failure_modes import FAILURE_MODES
from vilain_tamp.pipeline.protocol import DEFAULT_PROTOCOL
from vilain_tamp.pipeline.reading import READINGS

OVERALL = "overall"
SUMMARY_VERSION = 1
USAGE_FIELDS = ("calls", "cached_calls", "failed_calls", "prompt_tokens", "completion_tokens", "spent_prompt_tokens",
                "spent_completion_tokens", "latency_s")
DIGITS = 6


@dataclass
class SummaryRow:
    """The metrics of one task (or "overall") under one setting."""

    task: str
    method: str
    interpreter: str
    max_cp: int
    icl: int
    n: int  # trials evaluated (those with model_unavailable left out)
    success_rate: float
    plan_found_rate: float
    tp_mean: float
    mp_mean: float
    time_mean_s: float
    time_sd_s: float  # sample SD (n - 1); 0 for a single trial
    failure_modes: dict[str, float]
    problem_quality: dict[str, Any] | None
    errors: int  # episodes ended early by an input or model error (model_unavailable ones included)
    model_usage: dict[str, Any] | None = None
    #: failed trials per failure kind of their last attempt (state_mismatch, does_not_fit, no_ik, ...)
    failure_kinds: dict[str, int] = field(default_factory=dict)
    tasks: int | None = None  # overall rows: how many tasks were pooled
    task_mean_success_rate: float | None = None  # overall rows: mean of the per-task rates
    #: episodes the model endpoint could not serve: not in n, the rates or the four failure modes
    model_unavailable: int = 0
    model: str = ""  # the model a model-driven setting asked ("" for the rules interpreter)
    #: how the instructions were read (pipeline/reading.py): right, refused, wrong (a misread), over the
    #: trials that say; `paraphrase_reading` the same over the trials that read a paraphrase
    instruction_reading: dict[str, int] = field(default_factory=dict)
    paraphrase_reading: dict[str, int] = field(default_factory=dict)

    def setting(self) -> tuple[str, str, int, int]:
        return (self.method, self.interpreter, self.max_cp, self.icl)

    def group(self) -> tuple[str, str, int, int, str]:
        """The setting and the model: what keeps rows of a model study apart."""
        return (*self.setting(), self.model)

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        for name in ("model_usage", "tasks", "task_mean_success_rate"):
            if data[name] is None:
                del data[name]
        if not data["model"]:
            del data["model"]
        for name in ("instruction_reading", "paraphrase_reading"):
            if not data[name]:
                del data[name]
        return data


@dataclass
class Summary:
    """All rows, task rows in benchmark order then the overall rows."""

    rows: list[SummaryRow]
    episodes: int
    skipped_lines: list[int]
    execution: list[ExecutionRow] = field(default_factory=list)  # --execute sweeps only
    model_usage: dict[str, Any] | None = None  # the whole sweep's calls, tokens (and cost with a price table)
    prices: Prices | None = None  # the price table the costs were computed with
    labels: list[LabelRow] = field(default_factory=list)  # success per feasibility label
    #: where the episodes ran, in order of first use (None: unknown, episodes from before it was recorded)
    environments: tuple[EnvironmentFingerprint | None, ...] = ()
    #: how corrective planning ran (pipeline/protocol.py): "paper" or "robust"; a sweep runs one, so
    #: several (joined by "+") only in a results file put together by hand
    protocol: str = DEFAULT_PROTOCOL
    #: a sweep started from recorded failures (`eval --from-recorded-failures`): repairs per setting
    repairs: list[RepairRow] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        data = {"version": SUMMARY_VERSION, "protocol": self.protocol, "episodes": self.episodes,
                "skipped_lines": self.skipped_lines,
                "environments": [e.to_dict() if e is not None else None for e in self.environments],
                "rows": [row.to_dict() for row in self.rows]}
        if self.execution:
            data["execution"] = [row.to_dict() for row in self.execution]
        if self.labels:
            data["labels"] = [row.to_dict() for row in self.labels]
        if self.model_usage is not None:
            data["model_usage"] = self.model_usage
        if self.prices is not None:
            data["prices"] = self.prices
        if self.repairs:
            data["recorded_failure_repairs"] = [row.to_dict() for row in self.repairs]
        return data

    def models(self) -> list[str]:
        """The models of the sweep's model-driven rows, in order of appearance."""
        return list(dict.fromkeys(row.model for row in self.rows if row.model))

    def write(self, path: Path) -> Path:
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(self.to_dict(), indent=2) + "\n", encoding="utf-8")
        tmp.replace(path)
        return path

    def task_rows(self) -> list[SummaryRow]:
        return [row for row in self.rows if row.task != OVERALL]

    def overall_rows(self) -> list[SummaryRow]:
        return [row for row in self.rows if row.task == OVERALL]


def summarize(lines: Iterable[ResultLine], skipped_lines: Iterable[int] = (), prices: Prices | None = None) -> Summary:
    """Group, aggregate, and order the rows (`prices`: a price table for the costs, optional)."""
    ordered = sorted(lines, key=lambda line: line.key.sort_key())
    by_task: dict[tuple[str, str, str, int, int, str], list[ResultLine]] = {}  # task, setting, model
    by_setting: dict[tuple[str, str, int, int, str], list[ResultLine]] = {}  # setting, model
    for line in ordered:
        group = (*line.key.setting(), line.key.model)
        by_task.setdefault((line.key.task, *group), []).append(line)
        by_setting.setdefault(group, []).append(line)
    task_rows = [_row(group[0], *group[1:], members, prices) for group, members in by_task.items()]
    task_rows.sort(key=lambda r: (task_rank(r.task), r.task, r.group()))
    overall = []
    for group, members in sorted(by_setting.items()):
        row = _row(OVERALL, *group, members, prices)
        rates = [r.success_rate for r in task_rows if r.group() == group and r.n > 0]
        row.tasks = len([r for r in task_rows if r.group() == group])
        row.task_mean_success_rate = _round(statistics.fmean(rates)) if rates else None
        overall.append(row)
    protocols = sorted({line.protocol or DEFAULT_PROTOCOL for line in ordered}) or [DEFAULT_PROTOCOL]
    return Summary(task_rows + overall, len(ordered), sorted(skipped_lines), execution_rows(ordered),
                   model_usage=_usage(ordered, prices), prices=prices, labels=label_rows(ordered, DIGITS),
                   protocol="+".join(protocols), repairs=repair_rows(ordered))




def _row(task: str, method: str, interpreter: str, max_cp: int, icl: int, model: str, every: list[ResultLine],
         prices: Prices | None = None) -> SummaryRow:
    lines = [line for line in every if not model_unavailable(line)]
    n = len(lines)
    times = [line.time.total_s or 0.0 for line in lines]
    return SummaryRow(
        task=task, method=method, interpreter=interpreter, max_cp=max_cp, icl=icl, n=n,
        success_rate=_rate(line.success for line in lines),
        plan_found_rate=_rate(line.plan_found for line in lines),
        tp_mean=_mean(line.tp_attempts for line in lines),
        mp_mean=_mean(line.mp_attempts for line in lines),
        time_mean_s=_mean(times),
        time_sd_s=_round(statistics.stdev(times)) if n > 1 else 0.0,
        failure_modes={mode: _rate(line.failure_mode == mode for line in lines) for mode in FAILURE_MODES},
        problem_quality=_quality(lines),
        errors=sum(1 for line in every if line.error),
        model_usage=_usage(every, prices),
        failure_kinds=dict(sorted(Counter(line.failure_kind for line in lines if not line.success and line.failure_kind).items())),
        model_unavailable=len(every) - n,
        model=model,
        instruction_reading=_readings(lines),
        paraphrase_reading=_readings([line for line in lines if line.paraphrase > 0]),
    )


def _readings(lines: list[ResultLine]) -> dict[str, int]:
    """Trials per reading of the instruction (empty when no line says, as in older sweeps)."""
    said = [line.instruction_read for line in lines if line.instruction_read is not None]
    return {reading: said.count(reading) for reading in READINGS} if said else {}


def _quality(lines: list[ResultLine]) -> dict[str, Any] | None:
    """Mean precision/recall/F1 over the episodes whose final problem parsed (None if none did)."""
    scored = [line.problem_quality for line in lines if line.problem_quality]
    if not scored:
        return None
    out: dict[str, Any] = {"n": len(scored)}
    for part in QUALITY_PARTS:
        for score in QUALITY_SCORES:
            values = [q[part][score] for q in scored if isinstance(q.get(part), dict)
                      and isinstance(q[part].get(score), (int, float))]
            out[f"{part}_{score}"] = _mean(values) if values else None
    out["exact_rate"] = _rate(q.get("exact") is True for q in scored)
    out["plan_solves_ground_truth_rate"] = _rate(q.get("plan_solves_ground_truth") is True for q in scored)
    return out


def _usage(lines: list[ResultLine], prices: Prices | None = None) -> dict[str, Any] | None:
    """Totals of model calls, tokens and latency, and their cost (None when no episode called a model)."""
    used = [line.model_usage for line in lines if line.model_usage]
    if not used:
        return None
    totals: dict[str, Any] = {}
    for name in USAGE_FIELDS:
        if name.startswith("spent_") and not any(name in u for u in used):
            continue  # lines written before spent tokens were recorded
        values = [u.get(name, 0) or 0 for u in used]
        totals[name] = _round(sum(values)) if name == "latency_s" else int(sum(values))
    if prices is not None:
        totals.update(cost_of(used, prices))
    return totals


def _mean(values: Iterable[float]) -> float:
    values = list(values)
    return _round(statistics.fmean(values)) if values else 0.0


def _rate(flags: Iterable[bool]) -> float:
    flags = list(flags)
    return _round(sum(1 for f in flags if f) / len(flags)) if flags else 0.0


def _round(value: float) -> float:
    return round(float(value), DIGITS)
