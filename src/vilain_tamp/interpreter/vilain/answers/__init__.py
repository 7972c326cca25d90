"""Strict readers for what a model answers: boxes (JSON), PDDL sections and problems, plans (JSON).

Model output is untrusted input. Every reader here either returns a checked value or raises
`AnswerError`, whose text is written for the model: it says what was wrong and what to answer
instead, so the conversation can ask once more (see `estimators.conversation`). Nothing is ever
evaluated; JSON goes through `json.loads` plus shape checks, PDDL through the symbolic reader and
the problem validator. The only leniency is unwrapping a single Markdown code fence, because
chat models add one even when told not to and the fence carries no meaning.

The readers live with their kind of answer and are re-exported here: `text` (the error,
fences, the guard, strict JSON), `boxes` (detected objects), `pddl` (sections and problems),
`plans` (the baseline's plans, read by `interpreter/baseline.py` too).
"""

from __future__ import annotations

from vilain_tamp.interpreter.vilain.answers.boxes import BOXES_FORM, BOXES_SCHEMA, MAX_BOXES, LabelledBox, parse_boxes
from vilain_tamp.interpreter.vilain.answers.pddl import (
    check_goal,
    check_init,
    goal_text,
    init_text,
    object_lines,
    parse_problem_answer,
    placeholder_goal,
    problem_text,
    read_section,
    source_of_full,
)
from vilain_tamp.interpreter.vilain.answers.plans import MAX_PLAN_STEPS, PLAN_FORM, PLAN_SCHEMA, check_step, parse_plan
from vilain_tamp.interpreter.vilain.answers.text import (
    MAX_ANSWER_CHARS,
    AnswerError,
    ReaderBug,
    describe_issue,
    describe_issues,
    parse_json,
    strip_fences,
)

__all__ = [
    "AnswerError",
    "BOXES_FORM",
    "BOXES_SCHEMA",
    "LabelledBox",
    "MAX_ANSWER_CHARS",
    "MAX_BOXES",
    "MAX_PLAN_STEPS",
    "PLAN_FORM",
    "PLAN_SCHEMA",
    "ReaderBug",
    "check_goal",
    "check_init",
    "check_step",
    "describe_issue",
    "describe_issues",
    "goal_text",
    "init_text",
    "object_lines",
    "parse_boxes",
    "parse_json",
    "parse_plan",
    "parse_problem_answer",
    "placeholder_goal",
    "problem_text",
    "read_section",
    "source_of_full",
    "strip_fences",
]
