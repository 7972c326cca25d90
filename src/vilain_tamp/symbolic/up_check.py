"""A second opinion on problem text from unified-planning's PDDL reader.

Our reader gives positions and suggestions; unified-planning is an independent, widely used
implementation of PDDL's rules. Asking it after our reader accepted a problem catches anything
our reader lets through that other tools would reject, and reports it as an issue (with the
position unified-planning gives) instead of letting it surface later as a planner crash.
"""

from __future__ import annotations

import re

from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.issues import Issue, shorten

_POSITION = re.compile(r"line:?\s*(\d+),?\s*col:?\s*(\d+)", re.IGNORECASE)


def cross_check(text: str, domain: Domain) -> list[Issue]:
    """Parse domain + problem with unified-planning; an empty list means it agreed."""
    try:
        from unified_planning.io import PDDLReader
    except Exception as error:  # unified-planning missing or broken: say so, do not pretend
        return [
            Issue(
                kinds.INTERNAL_ERROR,
                f"cannot cross-check with unified-planning: {type(error).__name__}: {error}",
            )
        ]
    try:
        PDDLReader().parse_problem_string(domain.source, text)
    except Exception as error:  # any rejection by unified-planning is a finding about the text
        message = f"{type(error).__name__}: " + " ".join(str(error).split())
        line = column = None
        match = _POSITION.search(message) or _POSITION.search(repr(error))
        if match:
            line, column = int(match.group(1)), int(match.group(2))
        offending = None
        if line is not None:
            lines = text.splitlines()
            if 0 < line <= len(lines):
                offending = shorten(lines[line - 1].strip(), 80) or None
        return [
            Issue(
                kinds.REJECTED_BY_UNIFIED_PLANNING,
                f"unified-planning's PDDL reader rejects the problem: {shorten(message, 300)}",
                line,
                column,
                offending,
            )
        ]
    return []
