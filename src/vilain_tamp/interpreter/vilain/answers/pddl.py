"""Reading PDDL from a model's answer: one section, or a whole problem, validated.

Sections are checked the only way that is exact: assembled into a complete problem with the
known objects and run through the problem validator, so a section is accepted exactly when
the planner would accept the problem made of it. Also the helpers that write sections as text.
"""

from __future__ import annotations

import re
from typing import Mapping, Sequence

from vilain_tamp.interpreter.vilain.answers.text import (
    AnswerError,
    ReaderBug,
    describe_issues,
    guarded_text,
    strip_fences,
)
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.issues import INTERNAL_ERROR, shorten
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.sexpr import SList, Symbol, read, source_of
from vilain_tamp.symbolic.validate import validate_problem


def read_section(text: str, head: str) -> str:
    """The source of the one `(head ...)` form the answer must consist of, e.g. `(:init ...)`."""
    body = guarded_text(strip_fences(text))
    example = {":init": "(:init (HandEmpty a_bot) ...)", ":goal": "(:goal (and ...))"}.get(head, f"({head} ...)")
    if not body:
        raise AnswerError(f"the answer is empty; expected {example}")
    result = read(body)
    if result.issues:
        raise AnswerError("the answer is not well-formed PDDL", result.issues)
    if result.unclosed:
        raise AnswerError(
            f"unbalanced parentheses: '{source_of(result.unclosed[-1], body)[:40]}' is never closed "
            f"({len(result.unclosed)} ')' missing)"
        )
    if result.extra_closers:
        extra = result.extra_closers[0]
        raise AnswerError(f"unbalanced parentheses: a ')' at line {extra.line} column {extra.column} closes nothing")
    forms = result.forms
    sections = [form for form in forms if isinstance(form, SList) and form.head == head]
    if len(sections) == 1 and len(forms) == 1:
        return source_of_full(sections[0], body)
    if any(isinstance(form, SList) and form.head == "define" for form in forms):
        raise AnswerError(f"answer with only the {head} section, like {example}, not a whole (define ...) problem")
    if len(sections) > 1:
        raise AnswerError(f"the answer has {len(sections)} {head} sections; merge them into one")
    stray = next((form for form in forms if form not in sections), None)
    if stray is not None and sections:
        raise AnswerError(
            f"unexpected text '{source_of(stray, body)[:40]}' outside the {head} section; answer with the section only"
        )
    found = forms[0]
    what = found.text if isinstance(found, Symbol) else source_of(found, body)[:40]
    raise AnswerError(f"expected the answer to be {example}, but it starts with '{shorten(what, 40)}'")


def source_of_full(node: SList, text: str) -> str:
    """The exact source of a closed list (no shortening: it is PDDL to keep, not to quote)."""
    return text[node.start : node.end]


def object_lines(objects: Mapping[str, str]) -> list[str]:
    """`name - type` lines for an :objects section."""
    return [f"{name} - {kind}" for name, kind in objects.items()]


def problem_text(
    name: str,
    domain_name: str,
    objects: Mapping[str, str],
    init: str,
    goal: str,
    comments: Sequence[str] = (),
) -> str:
    """A problem assembled from sections given as PDDL text (used before the sections are valid)."""
    out = [f"; {line}" for line in comments]
    out += [f"(define (problem {name})", f"  (:domain {domain_name})", "  (:objects"]
    out += [f"    {line}" for line in object_lines(objects)]
    out += ["  )", "  " + init.strip(), "  " + goal.strip(), ")"]
    return "\n".join(out) + "\n"


def init_text(atoms: Sequence[Atom] | frozenset[Atom]) -> str:
    """An :init section of these facts, one a line in a fixed order (so equal sets read alike)."""
    lines = "".join(f"\n    {atom}" for atom in sorted(atoms, key=lambda atom: (atom.key(), atom)))
    return f"(:init{lines}\n  )"


def goal_text(literals: Sequence[Literal]) -> str:
    """A :goal section of these literals, in their order."""
    lines = "".join(f"\n    {literal}" for literal in literals)
    return f"(:goal (and{lines}\n  ))"


def placeholder_goal(objects: Mapping[str, str], domain: Domain) -> Literal | None:
    """Some well-typed fact over the objects, so an :init section can be checked in a full problem."""
    for predicate, params in domain.predicates.items():
        args: list[str] = []
        for param in params:
            fitting = next((name for name, kind in objects.items() if domain.is_subtype(kind, param.type)), None)
            if fitting is None:
                break
            args.append(fitting)
        else:
            return Literal(Atom(predicate, tuple(args)))
    return None


def _validated(text: str, domain: Domain, section: str | None, reason: str) -> Problem:
    report = validate_problem(text, domain, cross_check=False)
    if any(issue.kind == INTERNAL_ERROR for issue in report.issues):
        raise ReaderBug(describe_issues(report.issues))
    if not report.valid or report.problem is None:
        raise AnswerError(reason, report.issues, section)
    return report.problem


_NOT_FITTING = "the answer does not fit the domain and the objects:"


def check_init(text: str, objects: Mapping[str, str], domain: Domain) -> frozenset[Atom]:
    """The facts of an `(:init ...)` answer, checked against the domain and the known objects."""
    section = read_section(text, ":init")
    goal = placeholder_goal(objects, domain)
    if goal is None:
        raise ReaderBug("no fact of the domain fits the objects, so an :init section cannot be checked")
    problem = _validated(problem_text("check", domain.name, objects, section, goal_text([goal])), domain, section, _NOT_FITTING)
    return problem.init


def check_goal(text: str, objects: Mapping[str, str], init: frozenset[Atom], domain: Domain) -> Problem:
    """The problem made of the objects, the checked initial facts and the `(:goal ...)` answer."""
    section = read_section(text, ":goal")
    return _validated(problem_text("check", domain.name, objects, init_text(init), section), domain, section, _NOT_FITTING)


def parse_problem_answer(text: str, domain: Domain) -> Problem:
    """A complete `(define (problem ...))` answer, validated against the domain."""
    body = guarded_text(strip_fences(text))
    if not body:
        raise AnswerError("the answer is empty; expected a complete (define (problem ...) ...) problem")
    return _validated(body, domain, body, "the answer is not a valid problem of this domain:")


def last_block(text: str, head: str) -> str:
    """The last complete `(head ...)` form in an answer that reasons before it (the authors' prompting).

    Strict: the block must open with `(head` and close with its own parenthesis (a `;` comment
    runs to the end of its line and its parentheses do not count); an answer without a complete
    one is unusable, whatever it says around it."""
    body = guarded_text(text)
    example = {":init": "(:init ...)", ":goal": "(:goal (and ...))", "define": "(define (problem ...) ...)"}.get(
        head, f"({head} ...)")
    opening = re.compile(r"\(\s*" + re.escape(head) + r"(?![A-Za-z0-9_\-])", re.IGNORECASE)
    complete: list[str] = []
    unclosed = 0
    closes = _closings(body)
    for match in opening.finditer(body):
        end = closes.get(match.start())
        if end is None:
            unclosed += 1
        else:
            complete.append(body[match.start():end + 1])
    if not complete:
        why = f"its {example} block is never closed" if unclosed else f"it has no {example} block"
        raise AnswerError(f"the answer cannot be used: {why}; end your answer with one complete {example} block")
    return complete[-1]


def _closings(text: str) -> dict[int, int]:
    """Each parenthesis that opens, by index, with the index of the one that closes it, in one pass
    (an answer at the length limit with thousands of unclosed blocks is still read in linear time).
    Parentheses in a `;` comment, which runs to the end of its line, do not count."""
    closes: dict[int, int] = {}
    open_at: list[int] = []
    i = 0
    while i < len(text):
        char = text[i]
        if char == ";":
            newline = text.find("\n", i)
            if newline < 0:
                break
            i = newline
        elif char == "(":
            open_at.append(i)
        elif char == ")" and open_at:
            closes[open_at.pop()] = i
        i += 1
    return closes
