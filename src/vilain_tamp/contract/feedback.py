"""Feedback: why an attempt of Algorithm 1 failed, as data plus the three rendered levels.

(a) the summary of stages with complete failures, (b) the execution trace of the symbolic plan
with `[FAILURE]` on the failed step, (c) a message naming the action, the arm, the objects and
the reason (the paper's Fig. "Motion Planning Failure Feedback"). Every layer that fails writes
this one type, so whoever reads feedback (the reviser, the record, the report) handles one type.
The motion level renders it in `motion/feedback.py`, the task level in `tamp/task_feedback.py`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from vilain_tamp.contract.failures import Failure, FailureKind, Parts, parts_from_json, parts_to_json
from vilain_tamp.contract.issues import Issue
from vilain_tamp.contract.measures import StateMismatch, read_text, read_texts
from vilain_tamp.contract.world_snapshot import WorldSnapshot

__all__ = ["Feedback", "FeedbackKind", "FeedbackSource"]


class FeedbackSource(StrEnum):
    """Which part of the system failed."""

    MOTION = "motion"  # the manipulation planner (or the dense replay of its solution)
    TASK_PLANNER = "task_planner"  # validation of the problem, or Fast Downward
    GROUNDING = "grounding"  # the plan names things the scene does not have
    INTERPRETER = "interpreter"  # the interpreter produced nothing usable
    MODEL = "model"  # the model endpoint could not be used (not a planning failure)
    EXECUTION = "execution"  # execution in physics found what the plan did not expect


class FeedbackKind(StrEnum):
    """What kind of failure, within its source. Task-planner kinds are Fast Downward's statuses."""

    MOTION_FAILURE = "motion_failure"
    VALIDATION = "validation"
    INVALID_PROBLEM = "invalid_problem"
    INVALID_PLAN = "invalid_plan"
    UNSOLVABLE = "unsolvable"
    UNSOLVED = "unsolved"
    TIMEOUT = "timeout"
    OUT_OF_MEMORY = "out_of_memory"
    ERROR = "error"
    UNKNOWN_OBJECT = "unknown_object"
    UNDECLARED_SKILL = "undeclared_skill"  # the domain has the action, but no skill realises it
    MODEL_UNAVAILABLE = "model_unavailable"
    EXECUTION_FAILURE = "execution_failure"


@dataclass(frozen=True)
class Feedback:
    """Why a plan could not be realised, as data plus the three rendered levels.

    `source`, `kind` and `reason` are checked against their enums when the record is made, so a
    typo is an error where it is written, not a silently unmatched branch where it is read. The
    record is frozen: whoever adds to it (`motion.feedback.with_perceived`) makes a new one.
    `collision` is the colliding pair of bodies (for people) and `parts` what those bodies are in
    the problem's symbols (for the reviser). `moments` are the worlds the failed stages the summary
    shows started from, each stored once and named by its failures' `moment` index, so the episode
    page and the viewer draw a failure from the record alone; None when none were stored (feedback
    of other sources, and motion feedback written before moments were stored).

    The parts other layers decide by are fields: `step_robot` (the failed step's own arm, which
    `robot`, the arm of the reason, may differ from), `budget_exhausted` and `stop_reason` (why the
    motion search stopped early), `perceived` (where perceived objects were thought to be, as
    (name, sentence) pairs), `issues` (what is wrong with an invalid problem; None when the task
    planner did not validate it), `unknown_objects` (what the plan names that the scene lacks) and
    `mismatch` (what the world holds instead of what a step assumed). In JSON they are keys of
    `details`, as they always were; `details` itself holds only free-form extras that nobody
    decides by (the planner's status and exit code, ...). A `details` given with one of those
    keys is read into its field (records and fixtures written before the fields).
    """

    source: FeedbackSource
    kind: FeedbackKind
    summary: str
    trace: str
    message: str
    failures: tuple[Failure, ...] = ()
    failed_step: int | None = None
    failed_action: str | None = None
    robot: str | None = None
    objects: tuple[str, ...] = ()
    reason: FailureKind | None = None  # the failure kind chosen as the reason (no_ik, collision, ...)
    collision: tuple[str, str] | None = None
    details: dict[str, Any] = field(default_factory=dict)
    parts: Parts | None = None
    moments: tuple[WorldSnapshot, ...] | None = None
    step_robot: str | None = None
    budget_exhausted: str | None = None
    stop_reason: str | None = None
    perceived: tuple[tuple[str, str], ...] = ()
    issues: tuple[Issue, ...] | None = None
    unknown_objects: tuple[str, ...] = ()
    mismatch: StateMismatch | None = None

    def __post_init__(self) -> None:
        if any(key in self.details for key in _TYPED_KEYS):
            details, typed = _typed(self.details, "feedback.details")
            object.__setattr__(self, "details", details)
            for name, value in typed.items():
                if value is not None and getattr(self, name) in (None, ()):
                    object.__setattr__(self, name, value)
        object.__setattr__(self, "perceived", tuple((str(n), str(t)) for n, t in self.perceived))
        object.__setattr__(self, "unknown_objects", tuple(self.unknown_objects))
        if self.issues is not None:
            object.__setattr__(self, "issues", tuple(self.issues))
        object.__setattr__(self, "source", FeedbackSource(self.source))
        object.__setattr__(self, "kind", FeedbackKind(self.kind))
        object.__setattr__(self, "failures", tuple(self.failures))
        object.__setattr__(self, "objects", tuple(self.objects))
        if self.reason is not None:
            object.__setattr__(self, "reason", FailureKind(self.reason))
        if self.collision is not None:
            object.__setattr__(self, "collision", (str(self.collision[0]), str(self.collision[1])))
        if self.moments is not None:
            object.__setattr__(self, "moments", tuple(self.moments))

    def render(self) -> str:
        """The whole feedback as one text, section by section, as a model will read it."""
        parts = []
        if self.summary:
            parts.append("--- Failure Comments ---\n" + self.summary)
        if self.trace:
            parts.append("--- Task Execution Trace ---\n" + self.trace)
        parts.append("--- Failure Message ---\n" + self.message)
        return "\n\n".join(parts)

    def to_dict(self) -> dict[str, Any]:
        """The record as plain JSON, as episode.json stores it (docs/episode-record.md)."""
        return {
            "source": self.source.value,
            "kind": self.kind.value,
            "summary": self.summary,
            "trace": self.trace,
            "message": self.message,
            "failures": [f.to_dict() for f in self.failures],
            "failed_step": self.failed_step,
            "failed_action": self.failed_action,
            "robot": self.robot,
            "objects": list(self.objects),
            "reason": self.reason.value if self.reason is not None else None,
            "collision": list(self.collision) if self.collision else None,
            "details": {**self.details, **self._typed_as_details()},
            "parts": parts_to_json(self.parts),
            **({"moments": [m.to_dict() for m in self.moments]} if self.moments is not None else {}),
        }

    @staticmethod
    def from_dict(data: dict[str, Any], where: str = "feedback") -> "Feedback":
        """The record `to_dict` wrote (ValueError for a source, kind or reason the enums do not have).

        Only the readers of records from files call this (pipeline/episode.py, for an episode
        record's attempts); everything in between passes the `Feedback` itself. A stored moment
        that does not read, or a failure's `moment` that names none, is a ValueError naming the field
        below `where` (the feedback's place in its record)."""
        moments = _moments(data.get("moments"), f"{where}.moments")
        failures = tuple(Failure.from_dict(f, f"{where}.failures[{i}]") for i, f in enumerate(data.get("failures", [])))
        for i, failure in enumerate(failures):
            if failure.moment is not None and failure.moment >= len(moments or ()):
                raise ValueError(f"{where}.failures[{i}].moment: expected the index of one of the {len(moments or ())} "
                                 f"stored moments, got {failure.moment}")
        stored = data.get("details", {})
        if not isinstance(stored, dict):
            raise ValueError(f"{where}.details: expected an object, got {type(stored).__name__}")
        details, typed = _typed(stored, f"{where}.details")
        return Feedback(
            source=FeedbackSource(data["source"]),
            kind=FeedbackKind(data["kind"]),
            summary=data.get("summary", ""),
            trace=data.get("trace", ""),
            message=data.get("message", ""),
            failures=failures,
            failed_step=data.get("failed_step"),
            failed_action=data.get("failed_action"),
            robot=data.get("robot"),
            objects=tuple(data.get("objects", ())),
            reason=FailureKind(data["reason"]) if data.get("reason") else None,
            collision=(str(data["collision"][0]), str(data["collision"][1])) if data.get("collision") else None,
            details=details,
            parts=parts_from_json(data.get("parts")),
            moments=moments,
            **typed,
        )

    def _typed_as_details(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.issues is not None:
            out["issues"] = [issue.to_dict() for issue in self.issues]
        if self.unknown_objects:
            out["unknown_objects"] = list(self.unknown_objects)
        if self.step_robot is not None:
            out["step_robot"] = self.step_robot
        if self.budget_exhausted is not None:
            out["budget_exhausted"] = self.budget_exhausted
        if self.stop_reason is not None:
            out["stop_reason"] = self.stop_reason
        if self.perceived:
            out["perceived"] = dict(self.perceived)
        if self.mismatch is not None:
            out.update(self.mismatch.to_details())
        return out


#: The keys of a feedback's `details` that may be its typed fields.
_TYPED_KEYS = frozenset({"step_robot", "budget_exhausted", "stop_reason", "perceived", "issues", "unknown_objects",
                         "unknown_object", "actual"})


def _typed(details: dict[str, Any], where: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """`details` without the keys of the typed fields, and those fields (ValueError naming the
    key below `where` for a malformed one). A mismatch is there when both `object` and `actual`
    are; `unknown_object` (one name) is an older spelling of `unknown_objects`."""
    issues = details.get("issues")
    if issues is not None and not isinstance(issues, (list, tuple)):
        raise ValueError(f"{where}.issues: expected a list of issues, got {type(issues).__name__}")
    perceived = details.get("perceived")
    if perceived is not None and (not isinstance(perceived, dict)
                                  or not all(isinstance(k, str) and isinstance(v, str) for k, v in perceived.items())):
        raise ValueError(f"{where}.perceived: expected an object of sentences by object name, got {perceived!r}")
    one = read_text(details.get("unknown_object"), f"{where}.unknown_object")
    mismatch = (StateMismatch.from_details(details, where)
                if "actual" in details and isinstance(details.get("object"), str) else None)
    typed: dict[str, Any] = {
        "step_robot": read_text(details.get("step_robot"), f"{where}.step_robot"),
        "budget_exhausted": read_text(details.get("budget_exhausted"), f"{where}.budget_exhausted"),
        "stop_reason": read_text(details.get("stop_reason"), f"{where}.stop_reason"),
        "perceived": tuple((perceived or {}).items()),
        "issues": (tuple(Issue.from_dict(issue, f"{where}.issues[{i}]") for i, issue in enumerate(issues))
                   if issues is not None else None),
        "unknown_objects": read_texts(details.get("unknown_objects"), f"{where}.unknown_objects") + ((one,) if one else ()),
        "mismatch": mismatch,
    }
    read = (_TYPED_KEYS - {"actual"}) | (set(StateMismatch.KEYS) if mismatch else set())
    return {k: v for k, v in details.items() if k not in read}, typed


def _moments(data: Any, where: str) -> tuple[WorldSnapshot, ...] | None:
    if data is None:
        return None
    if not isinstance(data, list):
        raise ValueError(f"{where}: expected a list of world snapshots, got {type(data).__name__}")
    return tuple(WorldSnapshot.from_dict(m, f"{where}[{i}]") for i, m in enumerate(data))
