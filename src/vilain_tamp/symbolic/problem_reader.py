"""The strict reader for problem text written by a model: a `Problem`, or issues saying why not.

It checks everything Fast Downward would trip over, and what the domain implies beyond that
(types, arity, the declared objects), and it says where: line and column of the offending
token, the token itself, and the closest valid name when there is one. It reports as many
independent issues as it can in one pass, so that one revision by the model can fix them all,
but stops after a broken parenthesis structure, where everything later would be noise.
"""

from __future__ import annotations

from typing import Iterator

from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic import names
from vilain_tamp.symbolic.domain import ROOT_TYPE, Domain, TypedParam
from vilain_tamp.symbolic.issues import Issue, shorten
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem import Problem
from vilain_tamp.symbolic.sexpr import Node, Positions, ReadResult, SList, Symbol, read, source_of
from vilain_tamp.symbolic.typed_list import split_typed_list

MAX_ISSUES = 50
MAX_SUGGESTION_CANDIDATES = 2000  # beyond this, searching for "did you mean" costs more than it helps

# Problem sections in the order PDDL requires them; the last two are valid PDDL we do not support.
SECTION_ORDER = (":domain", ":requirements", ":objects", ":init", ":goal", ":metric", ":constraints")
UNSUPPORTED_SECTIONS = {
    ":metric": "plan metrics are not supported: every action costs 1 and the planner finds a shortest plan",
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


def _preorder(forms: list[Node]) -> Iterator[tuple[SList | None, Node]]:
    """(parent, node) pairs in document order, without recursion (nesting is bounded anyway)."""
    stack: list[tuple[SList | None, Node]] = [(None, form) for form in reversed(forms)]
    while stack:
        parent, node = stack.pop()
        yield parent, node
        if isinstance(node, SList):
            stack.extend((node, child) for child in reversed(node.items))


def _listing(values: list[str], limit: int = 20) -> str:
    shown = ", ".join(values[:limit])
    return shown + (f", ... ({len(values)} in all)" if len(values) > limit else "")


class ProblemReader:
    """Reads one problem text against one domain; use `read_problem` rather than this class."""

    def __init__(self, text: str, domain: Domain) -> None:
        self.text = text
        self.domain = domain
        self.issues: list[Issue] = []
        self.truncated = False
        self.objects: dict[str, str] = {}
        self.declared: dict[str, tuple[str, Symbol | None]] = {  # key -> (canonical, where)
            names.key(constant): (constant, None) for constant in domain.constants
        }
        self.types: dict[str, str | None] = dict(domain.constants)  # canonical -> type or None
        self.predicate_keys = {names.key(name) for name in domain.predicates}
        self.typed = ":typing" in domain.requirements
        self.declared_names: list[str] = list(domain.constants)  # completed by _objects
        self._fitting: dict[str, list[str]] = {}  # parameter type -> objects of that type

    # -- recording issues --------------------------------------------------------------------

    def full(self) -> bool:
        """True once the issue list is capped: skip the (linear) search for suggestions then."""
        return len(self.issues) >= MAX_ISSUES

    def suggest(self, name: str, candidates: list[str]) -> str | None:
        """The closest candidate, unless the list is capped or absurdly long (keeps reading linear)."""
        if self.full() or len(candidates) > MAX_SUGGESTION_CANDIDATES:
            return None
        return names.closest(name, candidates)

    def issue(self, kind: str, message: str, node: Node | None, suggestion: str | None = None) -> None:
        if len(self.issues) >= MAX_ISSUES:
            self.truncated = True
            return
        if node is None:
            self.issues.append(Issue(kind, message, suggestion=suggestion))
            return
        text = node.text if isinstance(node, Symbol) else source_of(node, self.text)
        self.issues.append(Issue(kind, message, node.line, node.column, text, suggestion))

    def issue_at_end(self, kind: str, message: str, define: SList) -> None:
        """For what is missing: point at the ')' that closes the problem."""
        line, column = Positions(self.text).at(max(define.end - 1, 0))
        self.issues.append(Issue(kind, message, line, column, ")"))

    # -- structure ---------------------------------------------------------------------------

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
        return forms[position]  # type: ignore[return-value]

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
            if head is None or not head.startswith(":"):
                self._stray_in_body(item)
                continue
            if head not in SECTION_ORDER:
                suggestion = names.closest(head, SECTION_ORDER, 0.75)
                self.issue(
                    kinds.UNKNOWN_SECTION,
                    f"'{item.items[0].text}' is not a section of a PDDL problem; sections are "  # type: ignore[union-attr]
                    + " ".join(SECTION_ORDER[:5]),
                    item.items[0],  # type: ignore[union-attr]
                    suggestion,
                )
                continue
            if head in sections:
                first = sections[head]
                self.issue(
                    kinds.DUPLICATE_SECTION,
                    f"second {head} section (the first is at {first.line}:{first.column}); "
                    "merge them into one",
                    item.items[0],  # type: ignore[union-attr]
                )
                continue
            rank = SECTION_ORDER.index(head)
            if rank < last_rank:
                later = SECTION_ORDER[last_rank]
                self.issue(
                    kinds.SECTION_ORDER,
                    f"{head} must come before {later}; the order is " + " ".join(SECTION_ORDER[:5]),
                    item.items[0],  # type: ignore[union-attr]
                )
            last_rank = max(last_rank, rank)
            sections[head] = item  # type: ignore[assignment]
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
                f"'{item.items[0].text}' is not a section keyword; section keywords start with ':'",  # type: ignore[union-attr]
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

    def _objects(self, section: SList | None) -> None:
        if section is None:
            return
        entries, issues = split_typed_list(section.items[1:], self.text, "object")
        for issue in issues:
            if len(self.issues) < MAX_ISSUES:
                self.issues.append(issue)
        type_names = [name for name in self.domain.types]
        for entry in entries:
            name = entry.name
            type_name = self._object_type(entry.type, name, entry.dangling, type_names)
            if not names.is_name(name.text):
                what = "a variable" if names.is_variable(name.text) else (
                    "a number" if names.is_number(name.text) else "not a PDDL name" + names.odd_characters(name.text)
                )
                self.issue(
                    kinds.INVALID_NAME,
                    f"'{name.text}' is {what}; object names are an ASCII letter, then letters, digits, "
                    "'-' or '_'",
                    name,
                )
                continue
            clash = self._clash(name)
            if clash:
                self.issue(
                    kinds.NAME_CLASH,
                    f"'{name.text}' is already {clash}; give the object another name",
                    name,
                )  # still declared below, so that its uses are not reported as unknown too
            previous = self.declared.get(name.lower)
            if previous is not None:
                canonical, where = previous
                first = f"first at {where.line}:{where.column}" if where else "a constant of the domain"
                self.issue(kinds.DUPLICATE_OBJECT, f"'{name.text}' is declared twice ({first})", name)
                continue
            self.declared[name.lower] = (name.text, name)
            self.types[name.text] = type_name
            if type_name is not None:
                self.objects[name.text] = type_name
        self.declared_names = [canonical for canonical, _ in self.declared.values()]

    def _root_type_usable(self) -> bool:
        return any(param.type == ROOT_TYPE for params in self.domain.predicates.values() for param in params)

    def _clash(self, name: Symbol) -> str | None:
        """What a domain element of the same name is, if any (other tools reject such objects)."""
        where = f"of domain {self.domain.name}"
        if self.domain.type_name(name.text) or name.lower == ROOT_TYPE:
            return f"the name of a type {where}"
        if self.domain.predicate_name(name.text):
            return f"the name of a predicate {where}"
        if self.domain.action_name(name.text):
            return f"the name of an action {where}"
        if name.lower in RESERVED_WORDS - {"at"}:
            return "a reserved word of PDDL"
        return None

    def _object_type(self, node: Node | None, name: Symbol, dangling: bool, type_names: list[str]) -> str | None:
        if node is None:
            if dangling:
                return None
            if self.typed:
                self.issue(
                    kinds.MISSING_TYPE,
                    f"object '{name.text}' has no type; write '{name.text} - TYPE' with a type of domain "
                    f"{self.domain.name}: {_listing(type_names[1:])}",
                    name,
                )
                return None
            return ROOT_TYPE
        if isinstance(node, SList):
            self.issue(kinds.UNSUPPORTED_CONSTRUCT, "(either ...) types are not supported; give one type", node)
            return None
        canonical = self.domain.type_name(node.text)
        if canonical == ROOT_TYPE and not self._root_type_usable():
            self.issue(
                kinds.UNSUPPORTED_CONSTRUCT,
                f"objects of the root type 'object' fit no predicate of domain {self.domain.name}; give "
                f"'{name.text}' one of its types: {_listing(type_names[1:])}",
                node,
            )
            return None
        if canonical is None:
            self.issue(
                kinds.UNDECLARED_TYPE,
                f"type '{node.text}' is not declared in domain {self.domain.name}; its types are "
                f"{_listing(type_names)}",
                node,
                names.closest(node.text, type_names),
            )
        return canonical

    def _init(self, section: SList | None) -> list[Atom] | None:
        if section is None:
            return None
        atoms: list[Atom] = []
        ok = True
        for item in section.items[1:]:
            if not isinstance(item, SList) or item.head is None:
                self.issue(kinds.SYNTAX, "expected a fact in parentheses, like (HandEmpty a_bot)", item)
                ok = False
                continue
            head = item.head
            if head == "not":
                self.issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    "(not ...) cannot appear in :init: the initial state lists only the facts that are true "
                    "and every fact not listed is false; leave this fact out",
                    item,
                )
                ok = False
            elif head == "and":
                self.issue(
                    kinds.SYNTAX,
                    ":init takes facts one after another, not a formula; remove the (and ...) around them",
                    item,
                )
                ok = False
            elif head == "=" or head in CONNECTIVES and head not in self.predicate_keys:
                self.issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    f"'{head}' is not supported in :init (no numeric fluents, timed or quantified facts); "
                    "list plain facts like (HandEmpty a_bot)",
                    item,
                )
                ok = False
            else:
                atom = self._atom(item, ":init")
                if atom is None:
                    ok = False
                else:
                    atoms.append(atom)
        return atoms if ok else None

    def _goal(self, section: SList | None) -> list[Literal] | None:
        if section is None:
            return None
        formulas = section.items[1:]
        if not formulas:
            self.issue(kinds.EMPTY_GOAL, f"the goal is empty; write (:goal {GOAL_FORM})", section)
            return None
        if len(formulas) > 1:
            self.issue(
                kinds.SYNTAX,
                ":goal takes one formula; wrap several facts in (and ...)",
                formulas[1],
            )
        literals: list[tuple[Literal, SList]] = []
        ok = True
        pending: list[Node] = list(formulas)
        while pending:
            node = pending.pop(0)
            if not isinstance(node, SList) or node.head is None:
                self.issue(kinds.SYNTAX, f"expected a fact or (and ...) in :goal, like {GOAL_FORM}", node)
                ok = False
                continue
            head = node.head
            if head == "and":
                pending = list(node.items[1:]) + pending
                continue
            literal = self._goal_literal(node)
            if literal is None:
                ok = False
            else:
                literals.append((literal, node))
        if not ok:
            return None
        unique: list[Literal] = []
        for literal, node in literals:
            if literal in unique:
                continue
            if literal.negated() in unique:
                self.issue(
                    kinds.CONTRADICTORY_GOAL,
                    f"the goal asks for both {literal.negated()} and {literal}; no state satisfies both",
                    node,
                )
                return None
            unique.append(literal)
        if not unique:
            self.issue(kinds.EMPTY_GOAL, f"the goal (and) is empty; list the facts to reach, like {GOAL_FORM}", section)
            return None
        return unique

    def _goal_literal(self, node: SList) -> Literal | None:
        head = node.head
        if head == "not":
            if len(node.items) != 2 or not isinstance(node.items[1], SList) or node.items[1].head is None:
                self.issue(kinds.SYNTAX, "(not ...) takes exactly one fact, like (not (Grasping a_bot apple))", node)
                return None
            inner = node.items[1]
            if inner.head in ("not", "and") or inner.head in CONNECTIVES and inner.head not in self.predicate_keys:
                self.issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    f"(not ...) may only wrap a single fact here; the goal must be a conjunction of facts "
                    f"and negated facts, like {GOAL_FORM}",
                    node,
                )
                return None
            if ":negative-preconditions" not in self.domain.requirements:
                self.issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    f"negated goals need :negative-preconditions, which domain {self.domain.name} does not declare",
                    node,
                )
                return None
            atom = self._atom(inner, ":goal")
            return Literal(atom, False) if atom is not None else None
        if head == "=" or head in CONNECTIVES and head not in self.predicate_keys:
            self.issue(
                kinds.UNSUPPORTED_CONSTRUCT,
                f"'{node.items[0].text}' is not supported in :goal; the goal must be a conjunction of facts "  # type: ignore[union-attr]
                f"and negated facts, like {GOAL_FORM}",
                node,
            )
            return None
        atom = self._atom(node, ":goal")
        return Literal(atom) if atom is not None else None

    # -- facts -------------------------------------------------------------------------------

    def _atom(self, node: SList, section: str) -> Atom | None:
        head = node.items[0]
        assert isinstance(head, Symbol)
        predicates = list(self.domain.predicates)
        if not names.is_name(head.text):
            self.issue(
                kinds.INVALID_NAME,
                f"'{head.text}' is not a valid predicate name{names.odd_characters(head.text)}; names are "
                "ASCII letters, digits, '-' and '_'",
                head,
                names.closest(head.text, predicates),
            )
            return None
        predicate = self.domain.predicate_name(head.text)
        if predicate is None:
            suggestion = names.closest(head.text, predicates)
            known = "" if suggestion else f"; its predicates are {_listing(predicates)}"
            self.issue(
                kinds.UNKNOWN_PREDICATE,
                f"'{head.text}' is not a predicate of domain {self.domain.name}{known}",
                head,
                suggestion,
            )
            return None
        params = self.domain.predicates[predicate]
        args = node.items[1:]
        arity_ok = len(args) == len(params)
        if not arity_ok:
            self.issue(
                kinds.WRONG_ARITY,
                f"'{predicate}' takes {len(params)} argument{'s' if len(params) != 1 else ''} "
                f"{self.domain.predicate_signature(predicate)} but got {len(args)}",
                node,
            )
        resolved: list[str] = []
        ok = arity_ok
        for position, arg in enumerate(args):
            param = params[position] if position < len(params) else None
            canonical = self._argument(arg, section)
            if canonical is None:
                ok = False
                continue
            if param is not None and arity_ok and not self._fits(canonical, param, predicate, position, arg):
                ok = False
                continue
            resolved.append(canonical)
        return Atom(predicate, tuple(resolved)) if ok else None

    def _argument(self, arg: Node, section: str) -> str | None:
        if isinstance(arg, SList):
            self.issue(kinds.SYNTAX, "facts take object names as arguments, not lists", arg)
            return None
        if names.is_variable(arg.text):
            self.issue(
                kinds.UNBOUND_VARIABLE,
                f"variables like {arg.text} cannot appear in {section}; use a declared object",
                arg,
            )
            return None
        if names.is_number(arg.text):
            self.issue(
                kinds.UNSUPPORTED_CONSTRUCT,
                f"numbers are not supported (domain {self.domain.name} has no numeric fluents); "
                "arguments are object names",
                arg,
            )
            return None
        declared = self.declared_names
        if not names.is_name(arg.text):
            self.issue(
                kinds.INVALID_NAME,
                f"'{arg.text}' is not a valid object name{names.odd_characters(arg.text)}; names are "
                "ASCII letters, digits, '-' and '_'",
                arg,
                self.suggest(arg.text, declared),
            )
            return None
        found = self.declared.get(arg.lower)
        if found is None:
            if self.full():
                self.truncated = True
                return None
            suggestion = self.suggest(arg.text, declared)
            known = "" if suggestion else f"; declared objects: {_listing(declared) or 'none'}"
            self.issue(kinds.UNKNOWN_OBJECT, f"'{arg.text}' is not declared in :objects{known}", arg, suggestion)
            return None
        return found[0]

    def _fits(self, obj: str, param: TypedParam, predicate: str, position: int, arg: Node) -> bool:
        obj_type = self.types.get(obj)
        if obj_type is None or self.domain.is_subtype(obj_type, param.type):
            return True  # an object with a missing or undeclared type was reported already
        if self.full():
            self.truncated = True
            return False
        if param.type not in self._fitting:
            self._fitting[param.type] = [
                name for name, kind in self.objects.items() if self.domain.is_subtype(kind, param.type)
            ]
        fitting = self._fitting[param.type]
        candidates = f" ({param.type} objects: {_listing(fitting)})" if fitting else ""
        self.issue(
            kinds.TYPE_MISMATCH,
            f"'{obj}' is a {obj_type}, but argument {position + 1} ({param.name}) of {predicate} must be "
            f"a {param.type}{candidates}",
            arg,
        )
        return False


def read_problem(text: str, domain: Domain) -> tuple[Problem | None, list[Issue]]:
    """Strictly read problem text (already known to be small text); never raises for bad text."""
    reader = ProblemReader(text, domain)
    problem = reader.read()
    return (problem if not reader.issues else None), reader.issues
