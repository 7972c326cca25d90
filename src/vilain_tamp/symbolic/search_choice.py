"""Which Fast Downward search a problem gets: optimal A* while that is cheap, greedy beyond.

`search="auto"` (the planner's default) is decided by a rule on the problem, not by a time-out,
so the same problem always gets the same search and the same plan.
"""

from __future__ import annotations

from vilain_tamp.symbolic.problem.value import Problem

__all__ = ["AUTO_SEARCH", "OPTIMAL_SEARCH", "OPTIMAL_UP_TO_GOALS", "SATISFICING_SEARCH", "resolve_search"]

#: optimal: the benchmark's plans are short, and shortest plans are easiest to execute
OPTIMAL_SEARCH = "astar(lmcut())"
#: greedy best-first on the FF heuristic with preferred operators: plans in a fraction of a second
#: where A* explodes (measured on benchmarks/scaling.py: 8 foods, 50 steps, 0.27 s; A* with
#: LM-cut took 2.6 s at 5 foods and ran out of 20 s at 6), at most a step or two longer
SATISFICING_SEARCH = "lazy_greedy([ff()], preferred=[ff()])"
#: `search="auto"`: OPTIMAL_SEARCH for problems of at most OPTIMAL_UP_TO_GOALS goal literals,
#: SATISFICING_SEARCH for larger ones (a rule on the problem, so the choice is deterministic; the
#: benchmark's problems have at most 4, so their plans stay optimal)
AUTO_SEARCH = "auto"
OPTIMAL_UP_TO_GOALS = 8


def resolve_search(search: str, problem: Problem) -> str:
    """The Fast Downward configuration `search` stands for on `problem` (see AUTO_SEARCH)."""
    if search.strip() != AUTO_SEARCH:
        return search
    return OPTIMAL_SEARCH if len(problem.goal) <= OPTIMAL_UP_TO_GOALS else SATISFICING_SEARCH
