"""The strict reader for problem text written by a model: a `Problem`, or issues saying why not.

It checks everything Fast Downward would trip over, and what the domain implies beyond that
(types, arity, the declared objects), and it says where: line and column of the offending
token, the token itself, and the closest valid name when there is one. It reports as many
independent issues as it can in one pass, so that one revision by the model can fix them all,
but stops after a broken parenthesis structure, where everything later would be noise.

The reader is one class, `ProblemReader`, made of a part per idea: this module reads the
structure (parentheses, `define`, the order of sections, :domain and :requirements), the
mixins read :objects (`objects`), :init and :goal (`init_goal`) and single
facts (`facts`) on the shared state of `reader_state`; the rules they enforce
are the data of `syntax`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, Mapping

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import issues as kinds, names
from vilain_tamp.symbolic.domain_value import Domain
from vilain_tamp.symbolic.issues import shorten
from vilain_tamp.symbolic.problem.init_goal import InitGoalReader
from vilain_tamp.symbolic.problem.objects import ObjectsReader
from vilain_tamp.symbolic.problem.syntax import (
    CONNECTIVES,
    GOAL_FORM,
    MAX_ISSUES,
    MAX_SUGGESTION_CANDIDATES,
    REQUIRED_SECTIONS,
    RESERVED_WORDS,
    SECTION_ORDER,
    UNSUPPORTED_SECTIONS,
)
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.sexpr import Node, ReadResult, SList, Symbol, read, source_of

__all__ = [
    "CONNECTIVES",
    "GOAL_FORM",
    "MAX_ISSUES",
    "MAX_SUGGESTION_CANDIDATES",
    "REQUIRED_SECTIONS",
    "RESERVED_WORDS",
    "SECTION_ORDER",
    "UNSUPPORTED_SECTIONS",
    "ProblemReader",
    "ProblemReading",
    "read_problem",
    "read_problem_sections",
]


def _preorder(forms: list[Node]) -> Iterator[tuple[SList | None, Node]]:
    """(parent, node) pairs in document order, without recursion (nesting is bounded anyway)."""
    stack: list[tuple[SList | None, Node]] = [(None, form) for form in reversed(forms)]
    while stack:
        parent, node = stack.pop()
        yield parent, node
        if isinstance(node, SList):
            stack.extend((node, child) for child in reversed(node.items))


class ProblemReader(InitGoalReader, ObjectsReader):
    """Reads one problem text against one domain; use `read_problem` rather than this class."""

    def read(self) -> Problem | None:
        result = read(self.text)
        if result.issues:
            self.issues.extend(result.issues)
            return None
        if not result.forms:
            self.issues.append(
                Issue(
                    kinds.EMPTY,
                    "the text contains no PDDL (it is empty, blank or only comments); "
                    "expected (define (problem NAME) (:domain ...) (:objects ...) (:init ...) (:goal ...))",
                    1,
                    1,
                    "",
                )
            )
            return None
        if result.unclosed:
            self._report_unclosed(result)
            return None
        if result.extra_closers:
            self._report_extra_closer(result)
            return None
        define = self._find_define(result.forms)
        if define is None:
            return None
        return self._read_define(define)

    def _report_unclosed(self, result: ReadResult) -> None:
        leaf_heads = self.predicate_keys | {"problem", ":domain", ":requirements", ":objects"}
        for parent, node in _preorder(result.forms):
            if not isinstance(node, SList):
                continue
            culprit: SList | None = None
            before: Node | None = None
            sublists = [item for item in node.items[1:] if isinstance(item, SList)]
            if node.head in leaf_heads and sublists:
                culprit, before = node, sublists[0]
            elif node.head == "not" and len(node.items) > 2:
                culprit, before = node, node.items[2]
            elif (
                node.head in SECTION_ORDER
                and parent is not None
                and parent.head != "define"
            ):
                culprit, before = parent, node
            if culprit is not None and before is not None:
                opened = shorten(self.text[culprit.start : before.start].strip(), 60)
                self.issues.append(
                    Issue(
                        kinds.SYNTAX,
                        f"missing ')': '{opened}' is not closed before '{source_of(before, self.text)[:40]}' "
                        f"at {before.line}:{before.column}",
                        culprit.line,
                        culprit.column,
                        opened,
                        opened + ")" if len(opened) < 60 else None,
                    )
                )
                return
        innermost = result.unclosed[-1]
        self.issues.append(
            Issue(
                kinds.SYNTAX,
                f"unbalanced parentheses: the '(' opening '{source_of(innermost, self.text)[:40]}' is never "
                f"closed (the text ends {len(result.unclosed)} ')' short)",
                innermost.line,
                innermost.column,
                "(",
            )
        )

    def _report_extra_closer(self, result: ReadResult) -> None:
        for form in result.forms:
            if isinstance(form, SList) and form.head == "define":
                for item in form.items[2:]:
                    if not (isinstance(item, SList) and item.head and item.head.startswith(":")):
                        self.issue(
                            kinds.SYNTAX,
                            f"unbalanced parentheses: '{source_of(item, self.text)[:40]}' is outside any "
                            "section; a ')' before it closes the previous section (or the problem) too early",
                            item,
                        )
                        return
                break
        extra = result.extra_closers[0]
        self.issue(kinds.SYNTAX, "unbalanced parentheses: this ')' has no '(' to close", extra)

    def _find_define(self, forms: list[Node]) -> SList | None:
        position = next(
            (i for i, form in enumerate(forms) if isinstance(form, SList) and form.head == "define"), None
        )
        if position is None:
            first = forms[0]
            self.issue(
                kinds.SYNTAX,
                f"expected the problem to start with '(define (problem NAME)', found "
                f"'{source_of(first, self.text)[:40]}'",
                first,
            )
            return None
        if position > 0:
            stray = forms[0]
            self.issue(
                kinds.SYNTAX,
                f"unexpected text '{source_of(stray, self.text)[:40]}' before the problem; the text must "
                "contain only PDDL, starting with '(define'",
                stray,
            )
        if position + 1 < len(forms):
            stray = forms[position + 1]
            self.issue(
                kinds.SYNTAX,
                f"unexpected text '{source_of(stray, self.text)[:40]}' after the end of the problem "
                "(the ')' that closes '(define' came before it)",
                stray,
            )
        define = forms[position]
        return define if isinstance(define, SList) else None  # (it is: found by its head)

    def _read_define(self, define: SList) -> Problem | None:
        header = define.items[1] if len(define.items) > 1 else None
        if isinstance(header, SList) and header.head == "domain":
            self.issue(
                kinds.SYNTAX,
                "this is a domain definition (define (domain ...)); expected a problem (define (problem NAME) ...)",
                header,
            )
            return None
        if not isinstance(header, SList) or header.head != "problem":
            self.issue(kinds.SYNTAX, "expected (problem NAME) right after 'define'", header or define)
            return None
        problem_name = self._problem_name(header)
        sections: dict[str, SList] = {}
        last_rank = -1
        for item in define.items[2:]:
            head = item.head if isinstance(item, SList) else None
            if not isinstance(item, SList) or head is None or not head.startswith(":"):
                self._stray_in_body(item)
                continue
            if head not in SECTION_ORDER:
                suggestion = names.closest(head, SECTION_ORDER, 0.75)
                self.issue(
                    kinds.UNKNOWN_SECTION,
                    f"'{item.head_text}' is not a section of a PDDL problem; sections are "
                    + " ".join(SECTION_ORDER[:5]),
                    item.items[0],
                    suggestion,
                )
                continue
            if head in sections:
                first = sections[head]
                self.issue(
                    kinds.DUPLICATE_SECTION,
                    f"second {head} section (the first is at {first.line}:{first.column}); "
                    "merge them into one",
                    item.items[0],
                )
                continue
            rank = SECTION_ORDER.index(head)
            if rank < last_rank:
                later = SECTION_ORDER[last_rank]
                self.issue(
                    kinds.SECTION_ORDER,
                    f"{head} must come before {later}; the order is " + " ".join(SECTION_ORDER[:5]),
                    item.items[0],
                )
            last_rank = max(last_rank, rank)
            sections[head] = item
        self.sections = sections
        for head, reason in UNSUPPORTED_SECTIONS.items():
            if head in sections:
                self.issue(kinds.UNSUPPORTED_CONSTRUCT, reason, sections[head].items[0])
        missing = [
            head
            for head in REQUIRED_SECTIONS
            if head not in sections and not (head == ":objects" and self.domain.constants)
        ]
        for head in missing:
            example = {
                ":domain": f"(:domain {self.domain.name})",
                ":objects": "(:objects a_bot b_bot - robot ...)",
                ":init": "(:init (HandEmpty a_bot) ...)",
                ":goal": "(:goal (and ...))",
            }[head]
            self.issue_at_end(
                kinds.MISSING_SECTION,
                f"the problem has no {head} section; add {example} before this ')'",
                define,
            )
        domain_name = self._domain_section(sections.get(":domain"))
        requirements = self._requirements(sections.get(":requirements"))
        self._objects(sections.get(":objects"))
        init = self._init(sections.get(":init"))
        goal = self._goal(sections.get(":goal"))
        if self.truncated:
            self.issues.append(
                Issue(kinds.TOO_MANY_ISSUES, f"stopped after {MAX_ISSUES} issues; fix these and check again")
            )
        if self.issues or problem_name is None or domain_name is None or init is None or goal is None:
            return None
        return Problem(problem_name, self.domain.name, self.objects, frozenset(init), tuple(goal), requirements)

    def _stray_in_body(self, item: Node) -> None:
        if isinstance(item, SList) and item.head and names.closest(":" + item.head, SECTION_ORDER, 0.8):
            self.issue(
                kinds.UNKNOWN_SECTION,
                f"'{item.head_text}' is not a section keyword; section keywords start with ':'",
                item.items[0],
                names.closest(":" + item.head, SECTION_ORDER, 0.8),
            )
        elif isinstance(item, SList) and item.head in self.predicate_keys:
            self.issue(
                kinds.SYNTAX,
                "this fact is outside any section; facts belong in (:init ...) or (:goal ...)",
                item,
            )
        else:
            self.issue(
                kinds.SYNTAX,
                "unexpected element in the problem body; expected a section such as (:init ...)",
                item,
            )

    def _problem_name(self, header: SList) -> str | None:
        if len(header.items) < 2:
            self.issue(kinds.SYNTAX, "the problem has no name; write (problem NAME)", header)
            return None
        name = header.items[1]
        if len(header.items) > 2:
            self.issue(kinds.SYNTAX, "(problem NAME) takes exactly one name", header.items[2])
        if not isinstance(name, Symbol) or not names.is_name(name.text):
            self.issue(
                kinds.INVALID_NAME,
                "the problem name must be a PDDL name (an ASCII letter, then letters, digits, '-' or '_')",
                name,
            )
            return None
        return name.text

    # -- sections ----------------------------------------------------------------------------

    def _domain_section(self, section: SList | None) -> str | None:
        if section is None:
            return None
        values = section.items[1:]
        if len(values) != 1 or not isinstance(values[0], Symbol):
            self.issue(kinds.SYNTAX, f"expected (:domain {self.domain.name})", section)
            return None
        value = values[0]
        if value.lower != names.key(self.domain.name):
            self.issue(
                kinds.WRONG_DOMAIN,
                f"the problem is for domain '{value.text}', but the domain is '{self.domain.name}'",
                value,
                self.domain.name,
            )
            return None
        return self.domain.name

    def _requirements(self, section: SList | None) -> tuple[str, ...]:
        if section is None:
            return ()
        allowed = set(self.domain.requirements) | {":strips"}
        found: list[str] = []
        for item in section.items[1:]:
            if not isinstance(item, Symbol) or item.lower not in allowed:
                self.issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    f"requirement not declared by domain {self.domain.name}; it declares "
                    + " ".join(self.domain.requirements),
                    item,
                )
            elif item.lower not in found:
                found.append(item.lower)
        return tuple(found)


@dataclass(frozen=True)
class ProblemReading:
    """One reading: the problem (None when there are issues), the issues, and the sections read."""

    problem: Problem | None
    issues: list[Issue]
    sections: Mapping[str, SList]


def read_problem_sections(text: str, domain: Domain) -> ProblemReading:
    """Strictly read problem text, keeping the sections (positions and all) for a second reader."""
    reader = ProblemReader(text, domain)
    problem = reader.read()
    return ProblemReading(problem if not reader.issues else None, reader.issues, reader.sections)


def read_problem(text: str, domain: Domain) -> tuple[Problem | None, list[Issue]]:
    """Strictly read problem text (already known to be small text); never raises for bad text."""
    reading = read_problem_sections(text, domain)
    return reading.problem, reading.issues
