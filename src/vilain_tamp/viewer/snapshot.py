"""The world at a failed stage, for the viewer: recovered the way the episode page's snapshots are.

A failure stores the failing arm's configuration (`details.q`, or `joints`/`config`) and, for a
missing IK solution, the target pose (`details.target_tcp`), but not the rest of the world. As
the episode page does (pages/moment.py), the failed attempt's plan is planned again up to its
failed step with the episode's seed, and the failed stage's input state is the world it started
from; the stored configuration is then set on the arm. That costs about one motion-planning
call, so it happens on selection, once per attempt. When the search does not meet the stage
again (or the failure is not a motion failure), the world is where the verified plan stands
before that step if it began with the same steps, else the scene's start; the text says which.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.pages.moment import Replanned, replan_to_failure, stage_input
from vilain_tamp.symbolic.plans import parse_plan_text
from vilain_tamp.viewer.failures import FailedStage
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.state import WorldState

__all__ = ["MOTION_TIME_S", "SnapshotFinder", "SnapshotPose"]

MOTION_TIME_S = 30.0  # the sweep's and run's default motion budget: the search replays as recorded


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
    """Snapshot worlds of one episode's failed stages; remembers each attempt's replanning."""

    def __init__(self, model: KitchenModel, start: WorldState, record: Any, action_states: list[WorldState]) -> None:
        self.model, self.start, self.record = model, start, record
        self.action_states = action_states
        self._world = MotionWorld(model)
        self._replanned: dict[int, Replanned | None] = {}

    def _attempt_plan(self, attempt: int) -> list[str]:
        return next((list(a.plan) for a in self.record.attempts if a.index == attempt), [])

    def _again(self, failure: FailedStage) -> Replanned | None:
        if failure.attempt not in self._replanned:
            plan = self._attempt_plan(failure.attempt)
            again = None
            if failure.step and 1 <= failure.step <= len(plan) and failure.stage.startswith("plan/"):
                steps = parse_plan_text("\n".join(plan)).steps
                again = replan_to_failure(self.model.scene, steps, failure.step, int(self.record.seed),
                                          MOTION_TIME_S, self._world)
            self._replanned[failure.attempt] = again if again is not None and again.action is not None else None
        return self._replanned[failure.attempt]

    def _base(self, failure: FailedStage) -> tuple[WorldState, str]:
        again = self._again(failure)
        if again is not None and again.action is not None:
            stage = next((s for s in again.action.walk() if "/".join(s.path) == failure.stage), None)
            if stage is not None:
                return stage_input(stage, again.start), "the world this stage started from (planned again with the seed)"
        step = failure.step or 0
        if step > 1 and step - 1 < len(self.action_states) and \
                _same_prefix(self._attempt_plan(failure.attempt), list(self.record.plan), step - 1):
            return self.action_states[step - 1], f"where the verified plan stands before step {step}"
        return self.start, "the scene's start state"

    def find(self, failure: FailedStage) -> SnapshotPose:
        """The snapshot of `failure` (planning its attempt again the first time it is asked)."""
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
