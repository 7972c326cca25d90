"""Checking a PDDL problem and the planner's defaults, as `vilain-tamp validate` and `plan` use
them: the validator's report, the issues as compiler-style lines, and the limits and searches the
planner runs with unless told otherwise."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

from vilain_tamp.api.sources import ProblemSource

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.contract.issues import Issue
    from vilain_tamp.symbolic.domain import Domain
    from vilain_tamp.symbolic.validate import ValidationReport

__all__ = ["PlannerDefaults", "explain_issues", "planner_defaults", "validate_problem"]


@dataclass(frozen=True)
class PlannerDefaults:
    """What Fast Downward runs with unless told otherwise: CPU time, memory, and the search
    (`search` chooses `optimal_search` up to `optimal_up_to_goals` goal literals, else
    `satisficing_search`)."""

    time_limit_s: float
    memory_limit_mb: int
    search: str
    optimal_search: str
    optimal_up_to_goals: int
    satisficing_search: str


def planner_defaults() -> PlannerDefaults:
    """The symbolic planner's defaults, for help texts and flags."""
    from vilain_tamp.symbolic import planner

    return PlannerDefaults(planner.DEFAULT_TIME_LIMIT_S, planner.DEFAULT_MEMORY_LIMIT_MB, planner.DEFAULT_SEARCH,
                           planner.OPTIMAL_SEARCH, planner.OPTIMAL_UP_TO_GOALS, planner.SATISFICING_SEARCH)


def validate_problem(problem: ProblemSource | str | bytes, domain: Domain | None = None) -> ValidationReport:
    """Every issue of a problem (a `ProblemSource`, or the PDDL text itself) against the domain
    (default: the packaged one), with line and column; never raises for a bad problem (see
    `parse_problem` for one that does)."""
    from vilain_tamp.api.inputs import load_domain
    from vilain_tamp.symbolic.validate import validate_problem as validate

    data = problem.data if isinstance(problem, ProblemSource) else problem
    return validate(data, domain or load_domain())


def explain_issues(issues: Sequence[Issue], shown: str | None = None) -> str:
    """The issues one a line, as a compiler says them (`file:line:col: kind: message`)."""
    from vilain_tamp.symbolic.issues import render_issues

    return render_issues(list(issues), shown)
