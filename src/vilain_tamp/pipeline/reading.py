"""How the interpreter read the instruction: right, refused, or a wrong goal accepted (a misread).

The paper's failure modes judge the last attempt's plan; a reader of instructions is judged
apart, on its first problem: an interpreter that refuses an instruction asks the person to
rephrase (REFUSED), one that writes the ground truth's goal understood it (RIGHT), and one that
writes another goal misunderstood it (WRONG), whatever the planner does with that goal later.
Misreads are what a person must never meet, so sweeps count them apart from refusals
(evaluation/summary.py, "instruction_reading").
"""

from __future__ import annotations

from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem

__all__ = ["READINGS", "RIGHT", "REFUSED", "WRONG", "instruction_read"]

RIGHT, REFUSED, WRONG = "right", "refused", "wrong"
READINGS = (RIGHT, REFUSED, WRONG)


def instruction_read(ground_truth: Problem | None, first_problem: str, domain: Domain) -> str | None:
    """RIGHT or WRONG by the first problem's goal against the ground truth's (None without either)."""
    if ground_truth is None or not first_problem:
        return None
    parsed = parse_problem(first_problem, domain)
    if parsed.problem is None:
        return None  # not a goal at all: the task planner's failure, not a reading
    goal = {literal.key() for literal in parsed.problem.goal}
    return RIGHT if goal == {literal.key() for literal in ground_truth.goal} else WRONG
