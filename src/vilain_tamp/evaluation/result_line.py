"""One line of results.jsonl: an episode's key and the summary fields the metrics are made of.

The line leaves out the bulky parts of the record (scene, problems, trajectories, model calls);
those are in episodes/<key>.json (and its trajectories and execution files). Summary and report
are computed from these lines alone, so they can be rebuilt after a resume without rerunning
anything. A sweep with `--execute` adds `execution`: the modes and disturbance settings asked
for and one compact run per execution (lines without it, from older sweeps, still read).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from vilain_tamp.benchmark.dataset import LABELS
from vilain_tamp.contract.stats import Times
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.pipeline.failure_modes import FAILURE_MODES, failure_mode
from vilain_tamp.pipeline.protocol import PROTOCOLS
from vilain_tamp.pipeline.reading import READINGS

QUALITY_PARTS = ("objects", "init", "goal")
QUALITY_SCORES = ("precision", "recall", "f1")


def failure_mode_of(record: dict[str, Any]) -> str | None:
    """One of FAILURE_MODES, or None for a success, judged again from a record (an
    `EpisodeRecord.to_dict()`): the harness classifies every record itself, from its verdict and
    the feedback of its last attempt, with the pipeline's `failure_mode`, so the failure-mode
    figure means the same for every record in a sweep, whichever version of the pipeline wrote it."""
    attempts = record.get("attempts") or []
    last = attempts[-1].get("feedback") if attempts else None
    last = last if isinstance(last, dict) else {}
    return failure_mode(bool(record.get("success")), bool(record.get("plan_found")),
                        record.get("goal_reached_on_ground_truth"), last.get("source"), last.get("kind"))


@dataclass(frozen=True)
class ResultLine:
    """The summary of one finished episode."""

    key: EpisodeKey
    seed: int
    instruction: str
    paraphrase: int
    success: bool
    plan_found: bool
    goal_reached_on_ground_truth: bool | None
    tp_attempts: int
    mp_attempts: int
    attempts: int
    plan_length: int
    time: Times
    failure_mode: str | None
    problem_quality: dict[str, Any] | None
    model_usage: dict[str, Any] | None
    error: str | None
    episode: str  # the full record, relative to the sweep directory
    #: the failure kind of the last attempt's feedback (no_ik, collision, state_mismatch, does_not_fit, ...)
    failure_kind: str | None = None
    #: --execute: {"modes", "disturb" (asked for), "runs" (one per execution done), "records" (their file)}
    execution: dict[str, Any] | None = None
    #: the problem's label when the sweep ran (feasible, needs_correction, infeasible; None in older lines)
    label: str | None = None
    #: how the interpreter read the instruction (pipeline/reading.py: right, refused, wrong; None if unknown)
    instruction_read: str | None = None
    #: how corrective planning ran (pipeline/protocol.py: paper, robust; None in older lines, which ran robust)
    protocol: str | None = None

    def to_dict(self) -> dict[str, Any]:
        data = self.key.to_dict()
        for name in ("seed", "instruction", "paraphrase", "success", "plan_found", "goal_reached_on_ground_truth",
                     "tp_attempts", "mp_attempts", "attempts", "plan_length", "failure_mode",
                     "problem_quality", "model_usage", "error", "episode", "failure_kind"):
            data[name] = getattr(self, name)
        data["time"] = self.time.to_dict()
        if self.execution is not None:
            data["execution"] = self.execution
        if self.label is not None:
            data["label"] = self.label
        if self.instruction_read is not None:
            data["instruction_read"] = self.instruction_read
        if self.protocol is not None:
            data["protocol"] = self.protocol
        return data

    @staticmethod
    def from_record(key: EpisodeKey, record: dict[str, Any], paraphrase: int, episode: str,
                    execution: dict[str, Any] | None = None, label: str | None = None) -> "ResultLine":
        """The line of a finished episode record (an `EpisodeRecord.to_dict()`), with its executions
        and the problem's label."""
        return ResultLine(
            key=key,
            seed=int(record["seed"]),
            instruction=record["instruction"],
            paraphrase=paraphrase,
            success=bool(record["success"]),
            plan_found=bool(record["plan_found"]),
            goal_reached_on_ground_truth=record.get("goal_reached_on_ground_truth"),
            tp_attempts=int(record["tp_attempts"]),
            mp_attempts=int(record["mp_attempts"]),
            attempts=len(record.get("attempts") or []),
            plan_length=len(record.get("plan") or []),
            time=Times.from_dict(record["time"]),
            failure_mode=failure_mode_of(record),
            problem_quality=compact_quality(record.get("problem_quality")),
            model_usage=record.get("model_usage"),
            error=record.get("error"),
            episode=episode,
            failure_kind=None if record["success"] else failure_kind_of(record),
            execution=execution,
            label=label or None,
            instruction_read=record.get("instruction_read"),
            protocol=record.get("protocol") or "robust",
        )

    @staticmethod
    def from_dict(data: Any) -> "ResultLine":
        """Read a parsed line strictly; ValueError says what is wrong with it."""
        if not isinstance(data, dict):
            raise ValueError("not a JSON object")
        key = EpisodeKey.from_dict(data)
        _need(data, "success", bool)
        _need(data, "plan_found", bool)
        for name in ("seed", "tp_attempts", "mp_attempts"):
            _need(data, name, int)
        time = data.get("time")
        if not isinstance(time, dict) or not _is_number(time.get("total_s")):
            raise ValueError("'time' must be an object with a number 'total_s'")
        mode = data.get("failure_mode")
        if mode is not None and mode not in FAILURE_MODES:
            raise ValueError(f"unknown failure_mode {mode!r}")
        for name in ("problem_quality", "model_usage"):
            if data.get(name) is not None and not isinstance(data[name], dict):
                raise ValueError(f"'{name}' must be an object or null")
        label = data.get("label")
        if label is not None and label not in LABELS:
            raise ValueError(f"'label' must be one of {', '.join(LABELS)}, got {label!r}")
        read = data.get("instruction_read")
        if read is not None and read not in READINGS:
            raise ValueError(f"'instruction_read' must be one of {', '.join(READINGS)}, got {read!r}")
        protocol = data.get("protocol")
        if protocol is not None and protocol not in PROTOCOLS:
            raise ValueError(f"'protocol' must be one of {', '.join(PROTOCOLS)}, got {protocol!r}")
        return ResultLine(
            key=key, seed=data["seed"], instruction=str(data.get("instruction", "")),
            paraphrase=int(data.get("paraphrase") or 0), success=data["success"], plan_found=data["plan_found"],
            goal_reached_on_ground_truth=data.get("goal_reached_on_ground_truth"),
            tp_attempts=data["tp_attempts"], mp_attempts=data["mp_attempts"],
            attempts=int(data.get("attempts") or 0), plan_length=int(data.get("plan_length") or 0),
            time=Times.from_dict(time), failure_mode=mode,
            problem_quality=data.get("problem_quality"), model_usage=data.get("model_usage"),
            error=data.get("error"), episode=str(data.get("episode", "")),
            failure_kind=data["failure_kind"] if isinstance(data.get("failure_kind"), str) else None,
            execution=_execution(data.get("execution")),
            label=label,
            instruction_read=read,
            protocol=protocol,
        )


def failure_kind_of(record: dict[str, Any]) -> str | None:
    """The reason (or kind) of the last attempt's feedback in an episode record."""
    attempts = record.get("attempts") or []
    feedback = attempts[-1].get("feedback") if attempts and isinstance(attempts[-1], dict) else None
    if not isinstance(feedback, dict):
        return None
    kind = feedback.get("reason") or feedback.get("kind")
    return kind if isinstance(kind, str) else None


def compact_quality(quality: dict[str, Any] | None) -> dict[str, Any] | None:
    """Precision/recall/F1 of objects, init and goal, without the matched/missing name lists."""
    if not quality:
        return None
    out: dict[str, Any] = {}
    for part in QUALITY_PARTS:
        scores = quality.get(part) or {}
        out[part] = {name: scores.get(name) for name in QUALITY_SCORES}
    out["exact"] = quality.get("exact")
    out["plan_solves_ground_truth"] = quality.get("plan_solves_ground_truth")
    return out


def _execution(value: Any) -> dict[str, Any] | None:
    """The `execution` field read strictly: ValueError when its runs are not what the harness writes."""
    if value is None:
        return None
    if not isinstance(value, dict) or not isinstance(value.get("runs"), list):
        raise ValueError("'execution' must be an object with a list 'runs'")
    for name in ("modes", "disturb"):
        if not isinstance(value.get(name), list) or not all(isinstance(v, str) for v in value[name]):
            raise ValueError(f"'execution.{name}' must be a list of names")
    for run in value["runs"]:
        if not isinstance(run, dict) or not isinstance(run.get("mode"), str) or not isinstance(run.get("disturb"), str):
            raise ValueError("each execution run needs a 'mode' and a 'disturb' setting")
        if not isinstance(run.get("success"), bool) or not _is_number(run.get("size", 0.0)):
            raise ValueError("each execution run needs 'success' true or false and a number 'size'")
    return value


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _need(data: dict[str, Any], name: str, kind: type) -> None:
    value = data.get(name)
    ok = isinstance(value, kind) and (kind is bool or not isinstance(value, bool))
    if not ok:
        raise ValueError(f"'{name}' must be {'true or false' if kind is bool else 'an integer'}, got {value!r}")
