"""The failed stages of an episode, read from its attempts' feedback, for the viewer's list.

Each attempt that failed carries its feedback (docs/episode-record.md): the stage failures with
their comments, arm, objects and collision pairs. A search tries many candidates, so the same
stage often fails the same way many times; those are listed once with a count. Feedback without
stage failures (the task planner's, an unknown object) is listed as one entry of its attempt, so
every failed attempt shows up. A failure may store the arm configuration it failed in
(`details.q` or `details.config` for its arm, `details.joints` per arm) and, when no IK solution
reached it, the target pose (`details.target_tcp`); the viewer then shows exactly that pose.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable

__all__ = ["FailedStage", "MAX_LISTED", "failed_stages", "stored_joints"]

MAX_LISTED = 200  # entries in the list; a record with more says how many were left out


@dataclass(frozen=True)
class FailedStage:
    """One failed stage (or a failed attempt without stages), as the viewer lists it."""

    attempt: int
    step: int | None  # the failed plan step, from 1
    action: str | None
    stage: str  # the stage path, "plan/equip_tool_4/grasp_equip_tool_4/compute ik"
    kind: str
    robot: str | None
    objects: tuple[str, ...]
    collisions: tuple[tuple[str, str], ...]
    comment: str
    repeats: int = 1
    joints: dict[str, tuple[float, ...]] = field(default_factory=dict)  # stored configuration, if any
    target: tuple[tuple[float, ...], ...] | None = None  # the 4 x 4 TCP target that had no IK, if stored
    moment: int | None = None  # the index of the world its stage started from in the feedback's `moments`, if stored

    def label(self, width: int = 96) -> str:
        """One line for a dropdown: attempt, step, stage and comment."""
        where = f"step {self.step} {self.action}" if self.step else (self.action or "")
        tail = self.stage.split("/")[-1]
        text = f"attempt {self.attempt} · {where} · {tail}: {self.comment}".replace("\n", " ")
        text += f" (×{self.repeats})" if self.repeats > 1 else ""
        return text if len(text) <= width else text[:width - 1] + "…"

    def collision_bodies(self) -> tuple[str, ...]:
        """Every body named in a collision pair, in order of appearance."""
        return tuple(dict.fromkeys(name for pair in self.collisions for name in pair))


def _numbers(value: Any) -> tuple[float, ...] | None:
    if isinstance(value, (list, tuple)) and len(value) == 6 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return tuple(float(v) for v in value)
    return None


def _details(failure: dict[str, Any]) -> dict[str, Any]:
    found = failure.get("details")
    return found if isinstance(found, dict) else {}


def stored_joints(failure: dict[str, Any]) -> dict[str, tuple[float, ...]]:
    """The arm configuration a failure stored: `details.joints` ({arm: six angles}), or `config`
    (six angles of the failure's arm; `details.q` or `details.config` in records written before
    failures had `config`); empty when it stored none."""
    details = _details(failure)
    out: dict[str, tuple[float, ...]] = {}
    joints = details.get("joints")
    if isinstance(joints, dict):
        for robot, value in joints.items():
            q = _numbers(value)
            if isinstance(robot, str) and q is not None:
                out[robot] = q
    config = _numbers(failure.get("config")) or _numbers(details.get("q")) or _numbers(details.get("config"))
    robot = failure.get("robot")
    if config is not None and isinstance(robot, str):
        out.setdefault(robot, config)
    return out


def _target(failure: dict[str, Any]) -> tuple[tuple[float, ...], ...] | None:
    details = _details(failure)
    rows = details.get("target_tcp")
    if isinstance(rows, list) and len(rows) == 4 and all(
            isinstance(r, list) and len(r) == 4 and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                        for v in r) for r in rows):
        return tuple(tuple(float(v) for v in r) for r in rows)
    return None


def _moment(failure: dict[str, Any]) -> int | None:
    value = failure.get("moment")
    return value if isinstance(value, int) and not isinstance(value, bool) and value >= 0 else None


def _pairs(value: Any) -> tuple[tuple[str, str], ...]:
    pairs = []
    for pair in value or ():
        if isinstance(pair, (list, tuple)) and len(pair) == 2 and all(isinstance(n, str) for n in pair):
            pairs.append((pair[0], pair[1]))
    return tuple(pairs)


def _of_attempt(index: int, feedback: dict[str, Any]) -> Iterable[FailedStage]:
    step = feedback.get("failed_step") if isinstance(feedback.get("failed_step"), int) else None
    action = feedback.get("failed_action") if isinstance(feedback.get("failed_action"), str) else None
    failures = [f for f in feedback.get("failures") or () if isinstance(f, dict)]
    if not failures:
        message = str(feedback.get("message") or feedback.get("summary") or "").strip()
        pair = _pairs([feedback.get("collision")]) if feedback.get("collision") else ()
        yield FailedStage(index, step, action, f"({feedback.get('source') or 'feedback'})",
                          str(feedback.get("reason") or feedback.get("kind") or "failure"),
                          feedback.get("robot") if isinstance(feedback.get("robot"), str) else None,
                          tuple(str(o) for o in feedback.get("objects") or ()), pair,
                          message.splitlines()[0] if message else "")
        return
    for failure in failures:
        path = failure.get("stage_path")
        stage = "/".join(str(p) for p in path) if isinstance(path, list) else str(path or "")
        yield FailedStage(index, step, action, stage, str(failure.get("kind") or "failure"),
                          failure.get("robot") if isinstance(failure.get("robot"), str) else None,
                          tuple(str(o) for o in failure.get("objects") or ()), _pairs(failure.get("collisions")),
                          str(failure.get("comment") or ""), joints=stored_joints(failure), target=_target(failure),
                          moment=_moment(failure))


def failed_stages(attempts: Iterable[Any]) -> tuple[list[FailedStage], int]:
    """The failed stages of these attempts (records' `Attempt`s or their dicts), repeats merged,
    at most MAX_LISTED; and how many distinct ones were left out."""
    merged: dict[tuple, FailedStage] = {}
    for attempt in attempts:
        data = attempt if isinstance(attempt, dict) else attempt.to_dict()
        feedback = data.get("feedback")
        if not isinstance(feedback, dict):
            continue
        for entry in _of_attempt(int(data.get("index") or 0), feedback):
            key = (entry.attempt, entry.stage, entry.kind, entry.comment, entry.collisions,
                   tuple(sorted(entry.joints.items())), entry.target, entry.moment)
            seen = merged.get(key)
            merged[key] = entry if seen is None else FailedStage(**{**vars(seen), "repeats": seen.repeats + 1})
    listed = list(merged.values())
    return listed[:MAX_LISTED], max(0, len(listed) - MAX_LISTED)
