"""The budgets a TAMP call runs within, as the commands' flags give them: the counted motion
budget (collision queries) that decides a motion search, and its wall-clock safety limit."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from vilain_tamp.contract.budgets import MAX_QUERIES, WALL_CLOCK_LIMIT_S

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.tamp.solve import TampBudget

__all__ = ["MotionBudget", "default_motion_budget", "tamp_budget"]


@dataclass(frozen=True)
class MotionBudget:
    """One motion search's counted budget (`queries`, collision queries) and its outer wall-clock
    safety limit (`wall_clock_s`)."""

    queries: int
    wall_clock_s: float


def default_motion_budget() -> MotionBudget:
    """The motion budget every TAMP call has unless told otherwise (contract/budgets.py)."""
    return MotionBudget(MAX_QUERIES, WALL_CLOCK_LIMIT_S)


def tamp_budget(*, seed: int = 0, motion_time_s: float = WALL_CLOCK_LIMIT_S,
                motion_queries: int = MAX_QUERIES) -> TampBudget:
    """A `TampBudget` of the motion flags (the task planner's limits at their defaults)."""
    from vilain_tamp.tamp.solve import TampBudget

    return TampBudget(motion_time_s=motion_time_s, seed=seed, motion_queries=motion_queries)
