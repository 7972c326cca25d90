"""Running a stage tree: the first complete solution within a budget, or the failures."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

from vilain_tamp.contract.budgets import MAX_QUERIES, MAX_STAGE_ATTEMPTS, WALL_CLOCK_LIMIT_S
from vilain_tamp.motion.containers import ActionExhausted
from vilain_tamp.motion.core import BudgetExceeded, InterfaceState, Outcome, SearchContext, Stage


@dataclass
class MotionResult:
    """The outcome of planning one stage tree."""

    success: bool
    solution: Outcome | None
    root: Stage
    time_s: float
    attempts: int
    budget_exhausted: str | None = None  # why the search stopped early, if it did (a sentence)
    #: the same as data: one of contract/budgets.py STOP_REASONS
    stop_reason: str | None = None
    queries: int = 0  # collision queries the search made (0 without a meter)


def plan_stages(
    root: Stage,
    start: InterfaceState,
    *,
    wall_clock_limit_s: float = WALL_CLOCK_LIMIT_S,
    max_attempts: int = MAX_STAGE_ATTEMPTS,
    max_queries: int = MAX_QUERIES,
    meter: Callable[[], int] | None = None,
    seed: int = 0,
) -> MotionResult:
    """Search `root` depth-first from `start` and return its first complete solution.

    The search is bounded by counted work: `max_attempts` stage attempts and, when `meter` counts
    them (the collision checker's `queries`), `max_queries` collision queries; the wall-clock
    limit is a safety net whose hitting the result reports as `stop_reason` "wall_clock_limit"."""
    root.reset()
    ctx = SearchContext.create(wall_clock_limit_s, max_attempts, seed, max_queries=max_queries, meter=meter)
    began = time.perf_counter()
    solution: Outcome | None = None
    stopped: BudgetExceeded | None = None
    stream = root.expand(start, ctx)
    try:
        solution = next(stream, None)
    except BudgetExceeded as error:  # includes HopelessFailure and WallClockLimit
        stopped = error
    except ActionExhausted:  # no solution is left to find: an ordinary failure
        pass
    finally:
        stream.close()
    return MotionResult(
        success=solution is not None,
        solution=solution,
        root=root,
        time_s=time.perf_counter() - began,
        attempts=ctx.attempts,
        budget_exhausted=None if stopped is None else str(stopped),
        stop_reason=None if stopped is None else stopped.reason,
        queries=ctx.queries(),
    )
