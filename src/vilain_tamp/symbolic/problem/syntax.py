"""The rules of PDDL problem text that the strict reader enforces, as data.

Which sections a problem has and in which order, what we do not support and why, which words
PDDL reserves, and how many issues one reading reports: the reader's modules share these, and
messages quote them, so a model is told the same rule in the same words everywhere.
"""

from __future__ import annotations

MAX_ISSUES = 50
MAX_SUGGESTION_CANDIDATES = 2000  # beyond this, searching for "did you mean" costs more than it helps

# Problem sections in the order PDDL requires them; the last two are valid PDDL we do not support.
SECTION_ORDER = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric", ":constraints")
UNSUPPORTED_SECTIONS = {
    ":metric": "plan metrics are not supported: every action costs 1 and the planner finds a shortest plan (a short one beyond 8 goal literals)",
    ":constraints": "trajectory constraints are not supported",
}
REQUIRED_SECTIONS = (":domain", ":objects", ":init", ":goal")
CONNECTIVES = {"or", "forall", "exists", "imply", "when", "preference", "either", "at", "over"}
GOAL_FORM = "(and (isSliced cucumber) (not (Grasping a_bot cucumber)))"
# Words of PDDL's own syntax; an object with one of these names confuses readers.
RESERVED_WORDS = {
    "and", "or", "not", "either", "forall", "exists", "imply", "when", "define", "problem", "domain",
    "object", "preference", "at", "over",
}
