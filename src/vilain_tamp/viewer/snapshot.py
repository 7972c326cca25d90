"""The world at a failed stage, for the viewer: the moment its feedback stored, as the page draws it.

A motion failure's feedback stores the world each stage of its summary started from
(`Feedback.moments`, one index per failure, written where the feedback is built); a failure
stores the failing arm's configuration (`config`) and, for a missing IK
solution, the target pose (`target_tcp`). The viewer shows that stored world with the
stored configuration set on the arm: nothing is planned again. A failure without a stored
moment (a stage the summary does not show, another feedback, a record written before moments
were stored) is shown where the verified plan stands before its step if the attempt began with
the same steps, else at the scene's start; the text says which.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.pipeline.episode import EpisodeRecord
from vilain_tamp.viewer.failures import FailedStage
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.state import WorldState

__all__ = ["SnapshotFinder", "SnapshotPose"]

PREDATES_MOMENTS = "this record predates stored failure moments"


@dataclass(frozen=True)
class SnapshotPose:
    """The world to show for a failed stage, where it came from, and the targets with no IK."""

    state: WorldState
    where: str
    targets: tuple[np.ndarray, ...] = ()


def _same_prefix(a: list[str], b: list[str], n: int) -> bool:
    def norm(steps: list[str]) -> list[str]:
        return [" ".join(str(s).lower().replace("(", " ").replace(")", " ").split()) for s in steps[:n]]

    return len(a) >= n and len(b) >= n and norm(a) == norm(b)


class SnapshotFinder:
    """Snapshot worlds of one episode's failed stages, from its stored moments; a moment that does
    not fit the model is a ValueError when the finder is made."""

    def __init__(self, model: KitchenModel, start: WorldState, record: EpisodeRecord,
                 action_states: list[WorldState]) -> None:
        self.model, self.start, self.record = model, start, record
        self.action_states = action_states
        self._worlds: dict[tuple[int, int], WorldState] = {}
        for attempt in record.attempts:  # read every stored moment now: one that does not fit is an error at the door
            for index, snapshot in enumerate(attempt.feedback.moments or () if attempt.feedback else ()):
                where = f"attempt {attempt.index}: feedback.moments[{index}]"
                self._worlds[(attempt.index, index)] = WorldState.from_snapshot(snapshot, model, where)

    def _attempt_plan(self, attempt: int) -> list[str]:
        return next((list(a.plan) for a in self.record.attempts if a.index == attempt), [])

    def _feedback(self, attempt: int) -> Feedback | None:
        return next((a.feedback for a in self.record.attempts if a.index == attempt), None)

    def _base(self, failure: FailedStage) -> tuple[WorldState, str]:
        stored = self._worlds.get((failure.attempt, failure.moment)) if failure.moment is not None else None
        if stored is not None:
            return stored, "the world this stage started from (stored with the record)"
        feedback = self._feedback(failure.attempt)
        old = (feedback is not None and feedback.source is FeedbackSource.MOTION
               and feedback.kind is FeedbackKind.MOTION_FAILURE and feedback.moments is None)
        note = f"{PREDATES_MOMENTS}; " if old else "no stored moment; "
        step = failure.step or 0
        if step > 1 and step - 1 < len(self.action_states) and \
                _same_prefix(self._attempt_plan(failure.attempt), list(self.record.plan), step - 1):
            return self.action_states[step - 1], f"{note}where the verified plan stands before step {step}"
        return self.start, f"{note}the scene's start state"

    def find(self, failure: FailedStage) -> SnapshotPose:
        """The snapshot of `failure`."""
        state, where = self._base(failure)
        if failure.joints:
            for robot, q in failure.joints.items():
                if robot in self.model.robots:
                    state = state.with_joints(robot, np.array(q, dtype=float))
            where = f"the arm in the configuration the failure stored; {where}"
        else:
            where = f"no configuration stored; {where}"
        target = np.asarray(failure.target, dtype=float) if failure.target is not None else None
        ok = target is not None and target.shape == (4, 4) and bool(np.all(np.isfinite(target)))
        return SnapshotPose(state, where, (target,) if target is not None and ok else ())
