"""Validation of problem text against a domain: the gate every model-written problem passes.

`validate_problem` never raises. It runs the cheap guard (size, binary junk), our strict reader
(positions, suggestions) and, optionally, unified-planning's reader as a cross-check, and returns
a `ValidationReport`. A bug of ours becomes an `internal_error` issue, so that it is never
mistaken for (or fed back to a model as) a mistake in the problem.
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass, field
from typing import Any

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.guard import MAX_PROBLEM_BYTES, check_text
from vilain_tamp.symbolic.issues import render_issues
from vilain_tamp.symbolic.problem.reader import read_problem_sections
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.up_check import cross_check as up_cross_check
from vilain_tamp.symbolic.up_representatives import representative_text

__all__ = ["Issue", "ValidationReport", "validate_problem", "internal_error"]


@dataclass(frozen=True)
class ValidationReport:
    """Whether a problem text is usable, why not, and the problem when it is."""

    valid: bool
    issues: list[Issue] = field(default_factory=list)
    problem: Problem | None = None

    def to_dict(self) -> dict[str, Any]:
        """The CLI's JSON: `{"valid": bool, "issues": [...]}`."""
        return {"valid": self.valid, "issues": [issue.to_dict() for issue in self.issues]}

    def render(self, source: str | None = None) -> str:
        return render_issues(self.issues, source)


def internal_error(where: str, error: BaseException) -> Issue:
    """An issue that blames vilain-tamp, not the input, with the innermost frame for the bug report."""
    frames = traceback.extract_tb(error.__traceback__)
    at = f" at {frames[-1].filename.rsplit('/', 1)[-1]}:{frames[-1].lineno}" if frames else ""
    return Issue(
        kinds.INTERNAL_ERROR,
        f"internal error in {where} ({type(error).__name__}: {error}{at}); this is a bug in "
        "vilain-tamp, not a mistake in the input",
    )


def validate_problem(
    text: str | bytes,
    domain: Domain,
    *,
    cross_check: bool = True,
    max_bytes: int = MAX_PROBLEM_BYTES,
) -> ValidationReport:
    """Check problem text against a domain; never raises.

    `cross_check` also runs unified-planning's reader when ours accepts the text (about 0.1 s,
    the first call in a process about 1 s); it reads the text with repeated facts blanked
    (`up_representatives`), which gives its verdict at the same positions in linear time.
    """
    try:
        guarded = check_text(text, max_bytes)
        if guarded.text is None:
            return ValidationReport(False, guarded.issues)
        reading = read_problem_sections(guarded.text, domain)
        problem, issues = reading.problem, reading.issues
        if problem is None or issues:
            return ValidationReport(False, issues)
        if cross_check:
            thinned = representative_text(guarded.text, reading.sections, problem, domain)
            disagreement = up_cross_check(thinned, domain, source=guarded.text)
            if disagreement:
                return ValidationReport(False, disagreement)
        return ValidationReport(True, [], problem)
    except Exception as error:  # a bug of ours; the text may be fine
        return ValidationReport(False, [internal_error("the problem validator", error)])
