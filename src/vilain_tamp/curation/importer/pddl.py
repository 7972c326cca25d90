"""Translating the authors' PDDL problems into this project's cooking domain, on s-expressions.

Their problems differ from ours in known ways (DESIGN.md section 4): types written as unary
predicates in `:init` (`(Robot a_bot)`, `(PhysicalObject cucumber)`, `(Tool knife)`,
`(Location tray)`) and as undeclared types in `:objects` (`- PhysicalObject`); a two-argument
`(CanNotReach robot object)`; negative goals without `:negative-preconditions`; predicates
spelled in another case; facts of predicates our domain does not have (`Registered`). This
module reads their text with the project's s-expression reader (never eval, never regular
expressions over the file) and returns what the problem says, in our terms, with one `Change`
per translation. It does not decide the initial state: the importer derives that from the scene
it builds (so `CanNotReach` is recomputed from this kitchen's geometry) and records the
differences. Anything it cannot translate is an `ImportIssue` at the line and column of their text.

Robots: in their domain an arm acts only if a `(Robot x)` fact says it is a robot, which is how
their single-arm problems allow one arm; when a file has such facts, a robot declared in
`:objects` without one is left out of the problem (and the change says so).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vilain_tamp.curation.importer.report import Change, ImportIssue
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.reader import read_problem
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol, read
from vilain_tamp.symbolic.typed_list import split_typed_list

#: unary type predicates of the authors' domain (lower case) -> this project's type
TYPE_PREDICATES = {"robot": "robot", "physicalobject": "food", "tool": "tool", "location": "location"}
#: types written in their `:objects` (or ours) -> this project's type; `object` says nothing
OBJECT_TYPES = {**TYPE_PREDICATES, "food": "food"}
_SECTIONS = ("problem", ":domain", ":requirements", ":objects", ":init", ":goal")
_GOAL_CONNECTIVES = ("or", "forall", "exists", "imply", "when", "preference")


@dataclass(frozen=True)
class Translation:
    """An authors' problem in this project's terms (before the scene decides the initial state)."""

    file: str
    objects: dict[str, str]  # name -> robot, food, tool or location, in declaration order
    robots: tuple[str, ...]  # the arms the problem may use
    robots_restricted: bool  # True when a declared robot was left out (no (Robot x) fact)
    init: tuple[Atom, ...]  # their facts of this domain's predicates, CanNotReach removed
    at_nodes: dict[str, list[tuple[Atom, int, int]]]  # item -> its At facts with line, column
    goal: tuple[Literal, ...]
    changes: tuple[Change, ...]
    name: str = ""  # the authors' problem name
    cannot_reach: tuple[tuple[str, ...], ...] = ()  # the arguments of their CanNotReach facts, as written


class TranslationFailed(Exception):
    """The file cannot be translated: the issues say where and why."""

    def __init__(self, issues: list[ImportIssue], changes: list[Change]) -> None:
        super().__init__("; ".join(issue.render() for issue in issues))
        self.issues = issues
        self.changes = changes


def _flat(node: Node) -> str:
    if isinstance(node, Symbol):
        return node.text
    return "(" + " ".join(_flat(item) for item in node.items) + ")"


@dataclass
class _Translator:
    text: str
    file: str
    domain: Domain
    changes: list[Change] = field(default_factory=list)
    issues: list[ImportIssue] = field(default_factory=list)
    declared: dict[str, tuple[str | None, Symbol]] = field(default_factory=dict)  # name -> (type, where)
    facts: dict[str, list[tuple[str, Symbol]]] = field(default_factory=dict)  # name -> (type, where) from type facts
    renamed: set[str] = field(default_factory=set)
    spelled: set[str] = field(default_factory=set)
    unreachable: list[tuple[str, ...]] = field(default_factory=list)

    def change(self, what: str, before: str, after: str, why: str = "") -> None:
        self.changes.append(Change(self.file, what, before, after, why))

    def fail(self, kind: str, message: str, node: Node | None = None) -> None:
        self.issues.append(ImportIssue(self.file, kind, message, node.line if node else None, node.column if node else None))

    def name(self, symbol: Symbol) -> str:
        lowered = symbol.text.lower()
        if lowered != symbol.text and symbol.text not in self.renamed:
            self.renamed.add(symbol.text)
            self.change("object_name", symbol.text, lowered, "names are lower case in this project's scenes")
        return lowered

    def predicate(self, symbol: Symbol) -> str | None:
        canonical = self.domain.predicate_name(symbol.text)
        if canonical and canonical != symbol.text and symbol.text not in self.spelled:
            self.spelled.add(symbol.text)
            self.change("predicate_case", symbol.text, canonical, "the domain's spelling")
        return canonical

    # -- sections -------------------------------------------------------------------------
    def run(self) -> Translation:
        result = read(self.text)
        if result.issues or result.unclosed or result.extra_closers:
            _, issues = read_problem(self.text, self.domain)  # the strict reader's words for broken structure
            for issue in issues[:1] or result.issues[:1]:
                self.issues.append(ImportIssue(self.file, issue.kind, issue.message, issue.line, issue.column))
            raise TranslationFailed(self.issues, self.changes)
        defines = [f for f in result.forms if isinstance(f, SList) and f.head == "define"]
        if len(result.forms) != 1 or len(defines) != 1:
            where = result.forms[1] if len(defines) == 1 and len(result.forms) > 1 else (result.forms[0] if result.forms else None)
            self.fail("syntax", "expected exactly one (define (problem NAME) ...) form", where)
            raise TranslationFailed(self.issues, self.changes)
        sections: dict[str, SList] = {}
        for item in defines[0].items[1:]:
            head = item.head if isinstance(item, SList) else None
            if head is None or not isinstance(item, SList) or head not in _SECTIONS:
                self.fail("unsupported_section", f"'{_flat(item)[:40]}' is not a section this importer reads "
                          f"(expected {', '.join(_SECTIONS)})", item)
            elif head in sections:
                self.fail("syntax", f"a second {head} section", item)
            else:
                sections[head] = item
        for required in (":init", ":goal"):
            if required not in sections:
                self.fail("syntax", f"no {required} section", defines[0])
        if self.issues:
            raise TranslationFailed(self.issues, self.changes)
        self._domain(sections.get(":domain"))
        if ":objects" in sections:
            self._objects(sections[":objects"])
        init = self._init(sections[":init"])
        goal = self._goal(sections[":goal"])
        self._requirements(sections.get(":requirements"), any(not literal.positive for literal in goal))
        objects = self._types()
        if self.issues:
            raise TranslationFailed(self.issues, self.changes)
        robots, restricted = self._robots(objects)
        at_nodes: dict[str, list[tuple[Atom, int, int]]] = {}
        for atom, where in init:
            if atom.predicate == "At" and atom.args:
                at_nodes.setdefault(atom.args[0], []).append((atom, where.line, where.column))
        kept = tuple(dict.fromkeys(atom for atom, _ in init))
        header = sections.get("problem")
        name = header.items[1].text if header and len(header.items) == 2 and isinstance(header.items[1], Symbol) else ""
        return Translation(self.file, objects, robots, restricted, kept, at_nodes, tuple(goal), tuple(self.changes), name,
                           tuple(dict.fromkeys(self.unreachable)))

    def _domain(self, section: SList | None) -> None:
        given = section.items[1].text if section and len(section.items) == 2 and isinstance(section.items[1], Symbol) else None
        if given != self.domain.name:
            self.change("domain_name", given or "(none)", self.domain.name, "problems of this project's domain")

    def _requirements(self, section: SList | None, negative_goals: bool) -> None:
        ours = " ".join(self.domain.requirements)
        theirs = [item.text.lower() for item in section.items[1:] if isinstance(item, Symbol)] if section else []
        undeclared = negative_goals and ":negative-preconditions" not in theirs
        why = f"the domain declares what its problems need ({ours})"
        if undeclared:
            why += "; the goal negates facts without declaring :negative-preconditions"
        if section is not None:
            self.change("requirements", _flat(section), "(none: the domain's)", why)
        elif undeclared:
            self.change("requirements", "(none)", "(none: the domain's)", why)

    def _objects(self, section: SList) -> None:
        entries, issues = split_typed_list(section.items[1:], self.text, "object")
        for issue in issues:
            self.issues.append(ImportIssue(self.file, issue.kind, issue.message, issue.line, issue.column))
        groups: dict[int, tuple[str, str, list[str]]] = {}  # type node -> (theirs, ours, names)
        for entry in entries:
            if entry.name.text.startswith(("?", ":")) or not entry.name.text[0].isalpha():
                self.fail("bad_name", f"'{entry.name.text}' is not an object name", entry.name)
                continue
            kind: str | None = None
            if isinstance(entry.type, SList):
                self.fail("unsupported_type", f"'{_flat(entry.type)}': an object has one type here", entry.type)
                continue
            if isinstance(entry.type, Symbol) and entry.type.lower != "object":
                kind = OBJECT_TYPES.get(entry.type.lower)
                if kind is None:
                    self.fail("unknown_type", f"type '{entry.type.text}' of '{entry.name.text}' is neither one of the "
                              "authors' (Robot, PhysicalObject, Tool, Location) nor this domain's (robot, food, tool, "
                              "location)", entry.type)
                    continue
                if entry.type.text != kind:
                    groups.setdefault(id(entry.type), (entry.type.text, kind, []))[2].append(entry.name.text)
            name = self.name(entry.name)
            if name in self.declared:
                self.fail("duplicate_object", f"'{entry.name.text}' is declared twice", entry.name)
                continue
            self.declared[name] = (kind, entry.name)
        for theirs, ours, names in groups.values():
            self.change("object_type", f"{' '.join(names)} - {theirs}", f"{' '.join(n.lower() for n in names)} - {ours}",
                        "this project's type names")

    def _init(self, section: SList) -> list[tuple[Atom, Symbol]]:
        kept: list[tuple[Atom, Symbol]] = []
        for node in section.items[1:]:
            symbols = [i for i in node.items if isinstance(i, Symbol)] if isinstance(node, SList) else []
            if not isinstance(node, SList) or not node.items or len(symbols) != len(node.items):
                self.fail("unsupported_fact", f"'{_flat(node)[:40]}' is not a fact (expected (predicate object ...))", node)
                continue
            head = symbols[0]
            args = tuple(self.name(arg) for arg in symbols[1:])
            if head.lower in ("not", "="):
                self.fail("unsupported_fact", f"'{_flat(node)[:40]}': the initial state lists true facts only", node)
                continue
            if head.lower in TYPE_PREDICATES and len(args) == 1:
                kind = TYPE_PREDICATES[head.lower]
                self.facts.setdefault(args[0], []).append((kind, head))
                self.change("type_fact", _flat(node), f"{args[0]} - {kind}", "types are declared in :objects in this domain")
                continue
            if head.lower == "cannotreach":
                shape = ("two arguments (robot, object): unreachable anywhere in the authors' kitchen"
                         if len(args) == 2 else f"{len(args)} arguments")
                self.change("cannot_reach", _flat(node), "", f"{shape}; the true CanNotReach facts are recomputed from "
                            "this kitchen's geometry, which is not the authors'")
                self.unreachable.append(args)
                continue
            canonical = self.predicate(head)
            if canonical is None:
                self.change("unknown_predicate", _flat(node), "", f"'{head.text}' is not a predicate of this project's domain")
                continue
            kept.append((Atom(canonical, args), head))
        return kept

    def _goal(self, section: SList) -> list[Literal]:
        if len(section.items) != 2:
            self.fail("syntax", "expected (:goal (and ...))", section)
            return []
        body = section.items[1]
        parts = body.items[1:] if isinstance(body, SList) and body.head == "and" else [body]
        goal: list[Literal] = []
        for node in parts:
            positive = True
            atom = node
            if isinstance(node, SList) and node.head == "not" and len(node.items) == 2:
                positive, atom = False, node.items[1]
            if isinstance(atom, SList) and atom.head in _GOAL_CONNECTIVES:
                self.fail("unsupported_goal", f"'{atom.head}' in the goal; this project's goals are conjunctions of "
                          "facts and negated facts", atom)
                continue
            symbols = [i for i in atom.items if isinstance(i, Symbol)] if isinstance(atom, SList) else []
            if not isinstance(atom, SList) or not atom.items or len(symbols) != len(atom.items):
                self.fail("unsupported_goal", f"'{_flat(node)[:40]}' is not a goal fact", node)
                continue
            head = symbols[0]
            predicate = self.predicate(head) or head.text  # unknown ones stay for the strict reader to point at
            goal.append(Literal(Atom(predicate, tuple(self.name(a) for a in symbols[1:])), positive))
        return goal

    def _types(self) -> dict[str, str]:
        objects: dict[str, str] = {}
        for name in list(self.declared) + [n for n in self.facts if n not in self.declared]:
            declared, where = self.declared.get(name, (None, None))
            from_facts = self.facts.get(name, [])
            kinds = {kind for kind, _ in from_facts} | ({declared} if declared else set())
            if len(kinds) > 1:
                said = ([f"declared '{declared}' in :objects (line {where.line})"] if declared and where else []) + [
                    f"'{kind}' by ({node.text} {name}) at line {node.line}" for kind, node in from_facts]
                self.fail("conflicting_types", f"object '{name}' has two types: {'; '.join(said)}",
                          where or from_facts[0][1])
                continue
            if not kinds:
                self.fail("untyped_object", f"object '{name}' has no type: neither :objects nor a type fact "
                          "((Robot x), (PhysicalObject x), (Tool x), (Location x)) says what it is", where)
                continue
            kind = kinds.pop()
            if name not in self.declared:
                self.change("object_added", f"({from_facts[0][1].text} {name}) only", f"{name} - {kind}",
                            "declared from its type fact")
            objects[name] = kind
        return objects

    def _robots(self, objects: dict[str, str]) -> tuple[tuple[str, ...], bool]:
        robots = [name for name, kind in objects.items() if kind == "robot"]
        if not any(kind == "robot" for facts in self.facts.values() for kind, _ in facts):
            return tuple(robots), False
        usable = [name for name in robots if any(kind == "robot" for kind, _ in self.facts.get(name, []))]
        for name in robots:
            if name not in usable:
                del objects[name]
                self.change("robot_left_out", f"{name} - robot (no (Robot {name}) fact)", "",
                            f"in the authors' domain an arm acts only with a Robot fact: the problem may use "
                            f"{', '.join(usable) or 'no arm'} only")
        return tuple(usable), len(usable) < len(robots)


def translate_problem(text: str, file: str, domain: Domain) -> Translation:
    """Translate one authors' problem text; `file` names it in changes and issues.

    Raises TranslationFailed with every issue found (positions in their text).
    """
    return _Translator(text, file, domain).run()
