"""`PlannerResult`: what one Fast Downward call did, as a record.

A module of its own, below both the planner (`planner`, which makes them) and its cache
(`plan_cache`, which keeps copies), so that neither imports the other for it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import fd_exit_codes as fd
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.symbolic.search_choice import AUTO_SEARCH

__all__ = ["PlannerResult"]


@dataclass(frozen=True)
class PlannerResult:
    """What one planner call did: status, plan, the planner's exit code in words, time, issues."""

    status: str  # one of fd_exit_codes.STATUSES
    steps: list[PlanStep] = field(default_factory=list)
    exit_code: int | None = None  # None when Fast Downward was not started or did not finish
    exit_meaning: str = ""
    time_s: float = 0.0
    issues: list[Issue] = field(default_factory=list)
    log_tail: str = ""
    search: str = AUTO_SEARCH  # planner.DEFAULT_SEARCH
    limit: str | None = None  # the time limit that ended the run: fd.CPU_TIME_LIMIT or fd.WALL_CLOCK_LIMIT

    @property
    def solved(self) -> bool:
        return self.status == fd.SOLVED

    def to_dict(self) -> dict[str, Any]:
        """The CLI's JSON form."""
        return {
            "status": self.status,
            "plan": [str(step) for step in self.steps],
            "time_s": round(self.time_s, 3),
            "exit_code": self.exit_code,
            "exit_meaning": self.exit_meaning,
            "issues": [issue.to_dict() for issue in self.issues],
            "search": self.search,
            "limit": self.limit,
            "log_tail": self.log_tail,
        }
