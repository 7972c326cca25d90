"""Running a stage tree: the first complete solution within a budget, or the failures."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from vilain_tamp.motion.core import BudgetExceeded, InterfaceState, Outcome, SearchContext, Stage


@dataclass
class MotionResult:
    """The outcome of planning one stage tree."""

    success: bool
    solution: Outcome | None
    root: Stage
    time_s: float
    attempts: int
    budget_exhausted: str | None = None  # why the search stopped early, if it did

    def stats(self) -> dict[str, Any]:
        return {
            "motion_planning_s": round(self.time_s, 6),
            "stage_attempts": self.attempts,
            "budget_exhausted": self.budget_exhausted,
        }


def plan_stages(
    root: Stage,
    start: InterfaceState,
    *,
    time_budget_s: float = 20.0,
    max_attempts: int = 200_000,
    seed: int = 0,
) -> MotionResult:
    """Search `root` depth-first from `start` and return its first complete solution."""
    root.reset()
    ctx = SearchContext.create(time_budget_s, max_attempts, seed)
    began = time.perf_counter()
    solution: Outcome | None = None
    stopped: str | None = None
    stream = root.expand(start, ctx)
    try:
        solution = next(stream, None)
    except BudgetExceeded as error:  # includes HopelessFailure
        stopped = str(error)
    finally:
        stream.close()
    return MotionResult(
        success=solution is not None,
        solution=solution,
        root=root,
        time_s=time.perf_counter() - began,
        attempts=ctx.attempts,
        budget_exhausted=stopped,
    )
