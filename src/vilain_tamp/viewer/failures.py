"""The failed stages of an episode, read from its attempts' feedback, for the viewer's list.

Each attempt that failed carries its feedback (docs/episode-record.md): the stage failures with
their comments, arm, objects and collision pairs. A search tries many candidates, so the same
stage often fails the same way many times; those are listed once with a count. Feedback without
stage failures (the task planner's, an unknown object) is listed as one entry of its attempt, so
every failed attempt shows up. A failure may store the arm configuration it failed in (`config`)
and, when no IK solution reached it, the target pose (`target_tcp`); the viewer then shows
exactly that pose. The record's typed attempts are read (pipeline/episode.py reads the file).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable

from vilain_tamp.contract.failures import Failure
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.pipeline.episode import Attempt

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


def stored_joints(failure: Failure) -> dict[str, tuple[float, ...]]:
    """The arm configuration a failure stored ({its arm: its `config`}); empty when it stored none
    (records written before failures had `config` kept it in `details`, which the contract reads
    into `config`)."""
    if failure.config is None or failure.robot is None or len(failure.config) != 6:
        return {}
    return {failure.robot: failure.config}


def _of_attempt(index: int, feedback: Feedback) -> Iterable[FailedStage]:
    step, action = feedback.failed_step, feedback.failed_action
    if not feedback.failures:
        message = (feedback.message or feedback.summary).strip()
        pair = (feedback.collision,) if feedback.collision else ()
        yield FailedStage(index, step, action, f"({feedback.source.value})",
                          (feedback.reason or feedback.kind).value, feedback.robot, feedback.objects, pair,
                          message.splitlines()[0] if message else "")
        return
    for failure in feedback.failures:
        yield FailedStage(index, step, action, "/".join(failure.stage_path), failure.kind.value, failure.robot,
                          failure.objects, failure.collisions, failure.comment, joints=stored_joints(failure),
                          target=failure.target_tcp, moment=failure.moment)


def failed_stages(attempts: Iterable[Attempt]) -> tuple[list[FailedStage], int]:
    """The failed stages of these attempts (an episode record's), repeats merged, at most
    MAX_LISTED; and how many distinct ones were left out."""
    merged: dict[tuple, FailedStage] = {}
    for attempt in attempts:
        if attempt.feedback is None:
            continue
        for entry in _of_attempt(attempt.index, attempt.feedback):
            key = (entry.attempt, entry.stage, entry.kind, entry.comment, entry.collisions,
                   tuple(sorted(entry.joints.items())), entry.target, entry.moment)
            seen = merged.get(key)
            merged[key] = entry if seen is None else FailedStage(**{**vars(seen), "repeats": seen.repeats + 1})
    listed = list(merged.values())
    return listed[:MAX_LISTED], max(0, len(listed) - MAX_LISTED)
