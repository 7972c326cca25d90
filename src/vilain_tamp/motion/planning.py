"""Running a stage tree: the first complete solution within a budget, or the failures."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

from vilain_tamp.contract.budgets import MAX_QUERIES, MAX_STAGE_ATTEMPTS, WALL_CLOCK_LIMIT_S
from vilain_tamp.motion.containers import ActionExhausted, Checkpoint, PrefixNeeded, Task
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
    #: a resumed search that would have had to choose again in the prefix it skipped (no answer)
    prefix_needed: bool = False


_searches_started = [0]  # plan_stages calls in this process (a list: a module-level counter without `global`)


def searches_started() -> int:
    """How many searches this process has begun: a test reads it to see that drawing a stored
    failure (the episode page, the viewer) plans nothing."""
    return _searches_started[0]


def plan_stages(
    root: Stage,
    start: InterfaceState,
    *,
    wall_clock_limit_s: float = WALL_CLOCK_LIMIT_S,
    max_attempts: int = MAX_STAGE_ATTEMPTS,
    max_queries: int = MAX_QUERIES,
    meter: Callable[[], int] | None = None,
    seed: int = 0,
    resume: Checkpoint | None = None,
) -> MotionResult:
    """Search `root` depth-first from `start` and return its first complete solution.

    The search is bounded by counted work: `max_attempts` stage attempts and, when `meter` counts
    them (the collision checker's `queries`), `max_queries` collision queries; the wall-clock
    limit is a safety net whose hitting the result reports as `stop_reason` "wall_clock_limit".

    `resume`, a checkpoint of this plan's prefix from an earlier search (`root` a `Task`), goes on
    from there (`Task.resume`): the answer is the whole plan's search's, unless that search would
    have had to choose again in the prefix (`prefix_needed`: then there is no answer, and the
    caller searches the whole plan)."""
    if resume is not None and not isinstance(root, Task):
        raise TypeError(f"only a task resumes from a checkpoint, not a {type(root).__name__}")
    _searches_started[0] += 1
    root.reset()
    ctx = SearchContext.create(wall_clock_limit_s, max_attempts, seed, max_queries=max_queries, meter=meter)
    began = time.perf_counter()
    solution: Outcome | None = None
    stopped: BudgetExceeded | None = None
    prefix_needed = False
    stream = root.resume(resume, ctx) if isinstance(root, Task) and resume is not None else root.expand(start, ctx)
    try:
        solution = next(stream, None)
    except BudgetExceeded as error:  # includes HopelessFailure and WallClockLimit
        stopped = error
    except ActionExhausted:  # no solution is left to find: an ordinary failure
        pass
    except PrefixNeeded:
        prefix_needed = True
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
        prefix_needed=prefix_needed,
    )
