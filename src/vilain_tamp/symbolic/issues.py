"""Issues: the structured record of everything wrong with a piece of PDDL (or a plan).

Text written by a model is untrusted, so every reader in this package answers bad input with a
list of `Issue` records (contract/issues.py) instead of raising. An issue says what is wrong (`kind`, `message`),
where (1-based `line` and `column`, and the offending `text`) and, when one exists, a
`suggestion` that could replace `text` (the closest known name, a balanced form, ...). Text for
people and for language models is rendered from these records, never parsed back.
"""

from __future__ import annotations

from vilain_tamp.contract.issues import Issue

# Issue kinds. Readers may only use these names, so that consumers can switch on them.
SYNTAX = "syntax"  # the s-expression structure is wrong (parentheses, stray text, shape)
INVALID_NAME = "invalid_name"  # a token that is not a PDDL name (unicode, punctuation, ...)
EMPTY = "empty"  # no PDDL at all (empty, whitespace or comments only)
TOO_LARGE = "too_large"  # larger than the size limit, or nested deeper than the depth limit
NOT_TEXT = "not_text"  # binary data, undecodable bytes, control characters, not a string
MISSING_SECTION = "missing_section"  # e.g. no (:goal ...)
DUPLICATE_SECTION = "duplicate_section"  # e.g. two (:init ...) sections
UNKNOWN_SECTION = "unknown_section"  # a section keyword PDDL does not know, e.g. (:goals ...)
SECTION_ORDER = "section_order"  # sections must come as :domain :requirements :objects :init :goal
WRONG_DOMAIN = "wrong_domain"  # (:domain kitchen) against the cooking domain
UNSUPPORTED_CONSTRUCT = "unsupported_construct"  # valid PDDL that this domain/planner set-up rejects
UNKNOWN_PREDICATE = "unknown_predicate"
WRONG_ARITY = "wrong_arity"
UNKNOWN_OBJECT = "unknown_object"
TYPE_MISMATCH = "type_mismatch"
UNDECLARED_TYPE = "undeclared_type"
MISSING_TYPE = "missing_type"  # an object declared without a type in a typed domain
DUPLICATE_OBJECT = "duplicate_object"
NAME_CLASH = "name_clash"  # an object named like a type, predicate, action or PDDL keyword
UNBOUND_VARIABLE = "unbound_variable"  # ?x in the init or goal of a problem
EMPTY_GOAL = "empty_goal"
CONTRADICTORY_GOAL = "contradictory_goal"  # the goal asks for a fact and its negation
UNKNOWN_ACTION = "unknown_action"  # in plans
REJECTED_BY_UNIFIED_PLANNING = "rejected_by_unified_planning"  # our reader accepted, UP did not
PLANNER_INPUT_ERROR = "planner_input_error"  # Fast Downward's translator rejected the input
PLANNER_ERROR = "planner_error"  # Fast Downward failed for a reason that is not the problem's fault
PLANNER_NOT_FOUND = "planner_not_found"
PLAN_CHECK_FAILED = "plan_check_failed"  # Fast Downward's plan fails our own simulator
TOO_MANY_ISSUES = "too_many_issues"  # the list was cut; fix these first
INTERNAL_ERROR = "internal_error"  # a bug in vilain-tamp, not a problem with the input

ALL_KINDS = frozenset(
    value for name, value in dict(globals()).items() if name.isupper() and isinstance(value, str)
)


def render_issues(issues: list[Issue], source: str | None = None) -> str:
    """All issues, one per line, in the order they were found."""
    return "\n".join(issue.render(source) for issue in issues)


def shorten(text: str, limit: int = 80) -> str:
    """Offending text is quoted in messages; keep it readable when a model wrote a wall of it."""
    one_line = " ".join(text.split())
    return one_line if len(one_line) <= limit else one_line[: limit - 3] + "..."
