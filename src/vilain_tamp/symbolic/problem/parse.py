"""Reading problem text back into a `ParsedProblem`: the problem (or None) and every issue found,
in one call that never raises (the strict reader is `reader`, behind `validate`).
"""

from __future__ import annotations

from dataclasses import dataclass

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic.domain_value import Domain
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.validate import validate_problem

__all__ = ["ParsedProblem", "parse_problem"]


@dataclass(frozen=True)
class ParsedProblem:
    """The outcome of reading problem text: a problem when there were no issues."""

    problem: Problem | None
    issues: list[Issue]

    @property
    def ok(self) -> bool:
        return self.problem is not None


def parse_problem(text: str | bytes, domain: Domain, *, cross_check: bool = False) -> ParsedProblem:
    """Read problem text against a domain; never raises, answers bad text with issues.

    Builds on `validate_problem` (one reader, one set of rules); `cross_check` also asks
    unified-planning's reader, which is slower and rarely disagrees.
    """
    report = validate_problem(text, domain, cross_check=cross_check)
    return ParsedProblem(report.problem if report.valid else None, list(report.issues))
