"""Reads a PDDL domain (STRIPS with typing and negative preconditions) into a `Domain`.

The reader is strict for the same reason as the problem reader: what it accepts, Fast Downward
and unified-planning must accept too, and what it rejects is explained with a position. It
supports exactly the fragment our simulator executes: typed parameters, conjunctions of
(negated) atoms as preconditions and effects. Anything richer is an `unsupported_construct`.
"""

from __future__ import annotations

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import issues as kinds, names
from vilain_tamp.symbolic.domain_value import ROOT_TYPE, ActionSchema, Domain, TypedParam
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol, read, source_of
from vilain_tamp.symbolic.typed_list import split_typed_list

SUPPORTED_REQUIREMENTS = (":strips", ":typing", ":negative-preconditions")
_RICHER_CONNECTIVES = {"or", "forall", "exists", "imply", "when", "=", "either", "increase", "decrease"}


class _DomainReader:
    def __init__(self, text: str) -> None:
        self.text = text
        self.issues: list[Issue] = []
        self.requirements: list[str] = []
        self.types: dict[str, str | None] = {ROOT_TYPE: None}
        self.type_index: dict[str, str] = {ROOT_TYPE: ROOT_TYPE}
        self.constants: dict[str, str] = {}
        self.predicates: dict[str, tuple[TypedParam, ...]] = {}
        self.actions: dict[str, ActionSchema] = {}

    def issue(self, kind: str, message: str, node: Node, suggestion: str | None = None) -> None:
        self.issues.append(
            Issue(kind, message, node.line, node.column, source_of(node, self.text), suggestion)
        )

    # -- top level ---------------------------------------------------------------------------

    def read(self, path: str | None) -> Domain | None:
        result = read(self.text)
        self.issues.extend(result.issues)
        if result.issues:
            return None
        if result.unclosed:
            self.issue(kinds.SYNTAX, "this '(' is never closed", result.unclosed[-1])
            return None
        if result.extra_closers:
            self.issue(kinds.SYNTAX, "unexpected ')' with nothing to close", result.extra_closers[0])
            return None
        lists = result.forms
        if not lists:
            self.issues.append(Issue(kinds.EMPTY, "the domain text contains no PDDL", 1, 1, ""))
            return None
        define = lists[0]
        if len(lists) > 1:
            self.issue(kinds.SYNTAX, "unexpected text after the end of the domain definition", lists[1])
        if not isinstance(define, SList) or define.head != "define" or len(define.items) < 2:
            self.issue(kinds.SYNTAX, "expected (define (domain NAME) ...)", define)
            return None
        header = define.items[1]
        if (
            not isinstance(header, SList)
            or header.head != "domain"
            or len(header.items) != 2
            or not isinstance(header.items[1], Symbol)
            or not names.is_name(header.items[1].text)
        ):
            self.issue(kinds.SYNTAX, "expected (domain NAME) after 'define'", header)
            return None
        name = header.items[1].text
        sections = define.items[2:]
        # Declarations first, whatever order they were written in, so actions can refer to them.
        order = {":requirements": 0, ":types": 1, ":constants": 2, ":predicates": 3, ":action": 4}
        keyed: list[tuple[int, int, str, SList]] = []
        for position, section in enumerate(sections):
            if not isinstance(section, SList) or section.head is None or not section.head.startswith(":"):
                self.issue(kinds.SYNTAX, "expected a section such as (:predicates ...) or (:action ...)", section)
                continue
            if section.head not in order:
                suggestion = names.closest(section.head, order)
                self.issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    f"section {section.head} is not supported; a domain here has "
                    ":requirements, :types, :constants, :predicates and :action sections",
                    section.items[0],
                    suggestion if suggestion != section.head else None,
                )
                continue
            keyed.append((order[section.head], position, section.head, section))
        for _, _, head, section in sorted(keyed, key=lambda entry: (entry[0], entry[1])):
            getattr(self, "_" + head[1:])(section)
        if self.issues:
            return None
        return Domain(
            name=name,
            requirements=tuple(self.requirements),
            types=self.types,
            constants=self.constants,
            predicates=self.predicates,
            actions=self.actions,
            source=self.text,
            path=path,
        )

    # -- declarations ------------------------------------------------------------------------

    def _requirements(self, section: SList) -> None:
        for item in section.items[1:]:
            if not isinstance(item, Symbol) or item.lower not in SUPPORTED_REQUIREMENTS:
                self.issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    "unsupported requirement; supported: " + " ".join(SUPPORTED_REQUIREMENTS),
                    item,
                )
            elif item.lower not in self.requirements:
                self.requirements.append(item.lower)

    def _types(self, section: SList) -> None:
        entries, issues = split_typed_list(section.items[1:], self.text, "type")
        self.issues.extend(issues)
        parents: list[tuple[str, Node | None]] = []
        for entry in entries:
            if not names.is_name(entry.name.text):
                self.issue(kinds.INVALID_NAME, "not a valid type name", entry.name)
                continue
            if entry.name.lower in self.type_index and entry.name.lower != ROOT_TYPE:
                self.issue(kinds.SYNTAX, f"type '{entry.name.text}' is declared twice", entry.name)
                continue
            canonical = ROOT_TYPE if entry.name.lower == ROOT_TYPE else entry.name.text
            self.type_index[entry.name.lower] = canonical
            parents.append((canonical, entry.type))
        for canonical, parent_node in parents:
            if canonical == ROOT_TYPE:
                continue
            if parent_node is None:
                self.types[canonical] = ROOT_TYPE
            elif isinstance(parent_node, Symbol) and parent_node.lower in self.type_index:
                self.types[canonical] = self.type_index[parent_node.lower]
            elif isinstance(parent_node, SList):
                self.issue(kinds.UNSUPPORTED_CONSTRUCT, "(either ...) types are not supported", parent_node)
            else:
                self.issue(
                    kinds.UNDECLARED_TYPE,
                    f"parent type '{parent_node.text}' is not declared",
                    parent_node,
                    names.closest(parent_node.text, self.type_index.values()),
                )
        for canonical in list(self.types):  # a cycle would make subtype checks loop
            seen: list[str] = []
            current: str | None = canonical
            while current is not None:
                if current in seen:
                    self.issues.append(Issue(kinds.SYNTAX, f"type '{canonical}' is its own ancestor"))
                    self.types[canonical] = ROOT_TYPE
                    break
                seen.append(current)
                current = self.types.get(current)

    def _type_of(self, node: Node | None, what: str) -> str | None:
        if node is None:
            return ROOT_TYPE
        if isinstance(node, SList):
            self.issue(kinds.UNSUPPORTED_CONSTRUCT, "(either ...) types are not supported", node)
            return None
        canonical = self.type_index.get(node.lower)
        if canonical is None:
            self.issue(
                kinds.UNDECLARED_TYPE,
                f"type '{node.text}' of {what} is not declared in :types",
                node,
                names.closest(node.text, self.type_index.values()),
            )
        return canonical

    def _constants(self, section: SList) -> None:
        entries, issues = split_typed_list(section.items[1:], self.text, "constant")
        self.issues.extend(issues)
        for entry in entries:
            type_name = self._type_of(entry.type, f"constant '{entry.name.text}'")
            if not names.is_name(entry.name.text):
                self.issue(kinds.INVALID_NAME, "not a valid constant name", entry.name)
            elif names.lookup(names.index(self.constants), entry.name.text):
                self.issue(kinds.DUPLICATE_OBJECT, f"constant '{entry.name.text}' is declared twice", entry.name)
            elif type_name is not None:
                self.constants[entry.name.text] = type_name

    def _params(self, items: list[Node], owner: str) -> tuple[TypedParam, ...] | None:
        entries, issues = split_typed_list(items, self.text, "parameter")
        self.issues.extend(issues)
        params: list[TypedParam] = []
        seen: set[str] = set()
        ok = not issues
        for entry in entries:
            type_name = self._type_of(entry.type, f"parameter {entry.name.text} of {owner}")
            if not names.is_variable(entry.name.text):
                self.issue(kinds.SYNTAX, f"parameters of {owner} must be variables like ?x", entry.name)
                ok = False
            elif entry.name.lower in seen:
                self.issue(kinds.SYNTAX, f"parameter {entry.name.text} of {owner} is declared twice", entry.name)
                ok = False
            elif type_name is None:
                ok = False
            else:
                seen.add(entry.name.lower)
                params.append(TypedParam(entry.name.text, type_name))
        return tuple(params) if ok else None

    def _predicates(self, section: SList) -> None:
        for item in section.items[1:]:
            if not isinstance(item, SList) or not item.items or not isinstance(item.items[0], Symbol):
                self.issue(kinds.SYNTAX, "expected a predicate declaration like (At ?obj - item ?loc - location)", item)
                continue
            name = item.items[0]
            if not names.is_name(name.text):
                self.issue(kinds.INVALID_NAME, "not a valid predicate name", name)
                continue
            if names.lookup(names.index(self.predicates), name.text):
                self.issue(kinds.SYNTAX, f"predicate '{name.text}' is declared twice", name)
                continue
            params = self._params(item.items[1:], f"predicate {name.text}")
            if params is not None:
                self.predicates[name.text] = params

    # -- actions -----------------------------------------------------------------------------

    def _action(self, section: SList) -> None:
        items = section.items
        if len(items) < 2 or not isinstance(items[1], Symbol) or not names.is_name(items[1].text):
            self.issue(kinds.SYNTAX, "expected (:action NAME :parameters (...) :precondition ... :effect ...)", section)
            return
        name = items[1].text
        if names.lookup(names.index(self.actions), name):
            self.issue(kinds.SYNTAX, f"action '{name}' is declared twice", items[1])
            return
        fields: dict[str, Node] = {}
        position = 2
        while position < len(items):
            keyword = items[position]
            if not isinstance(keyword, Symbol) or keyword.lower not in (":parameters", ":precondition", ":effect"):
                self.issue(kinds.UNSUPPORTED_CONSTRUCT, f"unexpected element in action {name}", keyword)
                return
            if position + 1 >= len(items):
                self.issue(kinds.SYNTAX, f"{keyword.text} of action {name} has no value", keyword)
                return
            fields[keyword.lower] = items[position + 1]
            position += 2
        param_node = fields.get(":parameters")
        if param_node is not None and not isinstance(param_node, SList):
            self.issue(kinds.SYNTAX, f":parameters of action {name} must be a list", param_node)
            return
        params = self._params(param_node.items if isinstance(param_node, SList) else [], f"action {name}")
        if params is None:
            return
        variables = {param.name.lower(): param for param in params}
        preconditions = self._formula(fields.get(":precondition"), variables, f"precondition of {name}")
        effects = self._formula(fields.get(":effect"), variables, f"effect of {name}")
        if preconditions is None or effects is None:
            return
        negative = [literal for literal in preconditions if not literal.positive]
        if negative and ":negative-preconditions" not in self.requirements:
            self.issues.append(
                Issue(
                    kinds.UNSUPPORTED_CONSTRUCT,
                    f"action {name} has negative preconditions but the domain does not declare "
                    ":negative-preconditions in :requirements",
                    items[1].line,
                    items[1].column,
                    name,
                )
            )
            return
        self.actions[name] = ActionSchema(name, params, tuple(preconditions), tuple(effects))

    def _formula(self, node: Node | None, variables: dict[str, TypedParam], what: str) -> list[Literal] | None:
        if node is None:
            return []
        literals: list[Literal] = []
        pending = [node]
        while pending:
            current = pending.pop(0)
            if not isinstance(current, SList) or current.head is None:
                self.issue(kinds.SYNTAX, f"expected a literal or (and ...) in the {what}", current)
                return None
            if current.head == "and":
                pending = list(current.items[1:]) + pending
                continue
            positive = True
            atom_node = current
            if current.head == "not":
                if len(current.items) != 2 or not isinstance(current.items[1], SList):
                    self.issue(kinds.SYNTAX, f"(not ...) takes one atom in the {what}", current)
                    return None
                positive = False
                atom_node = current.items[1]
            atom = self._atom(atom_node, variables, what)
            if atom is None:
                return None
            literals.append(Literal(atom, positive))
        return literals

    def _atom(self, node: Node, variables: dict[str, TypedParam], what: str) -> Atom | None:
        if not isinstance(node, SList) or node.head is None:
            self.issue(kinds.SYNTAX, f"expected an atom in the {what}", node)
            return None
        if node.head in _RICHER_CONNECTIVES or node.head == "not":
            self.issue(kinds.UNSUPPORTED_CONSTRUCT, f"'{node.head}' is not supported (STRIPS only) in the {what}", node)
            return None
        predicate = names.lookup(names.index(self.predicates), node.head)
        if predicate is None:
            self.issue(
                kinds.UNKNOWN_PREDICATE,
                f"'{node.head_text}' is not a declared predicate (in the {what})",
                node.items[0],
                names.closest(node.head, self.predicates),
            )
            return None
        params = self.predicates[predicate]
        args = node.items[1:]
        if len(args) != len(params):
            self.issue(
                kinds.WRONG_ARITY,
                f"'{predicate}' takes {len(params)} arguments, got {len(args)} (in the {what})",
                node,
            )
            return None
        terms: list[str] = []
        for arg, param in zip(args, params):
            if not isinstance(arg, Symbol):
                self.issue(kinds.SYNTAX, f"expected a variable or constant (in the {what})", arg)
                return None
            if arg.text.startswith("?"):
                declared = variables.get(arg.lower)
                if declared is None:
                    self.issue(kinds.UNBOUND_VARIABLE, f"{arg.text} is not a parameter (in the {what})", arg)
                    return None
                term, term_type = declared.name, declared.type
            else:
                constant = names.lookup(names.index(self.constants), arg.text)
                if constant is None:
                    self.issue(kinds.UNKNOWN_OBJECT, f"'{arg.text}' is not a declared constant (in the {what})", arg)
                    return None
                term, term_type = constant, self.constants[constant]
            if not self._is_subtype(term_type, param.type):
                self.issue(
                    kinds.TYPE_MISMATCH,
                    f"{term} has type {term_type} but {predicate} expects {param.type} for {param.name} "
                    f"(in the {what})",
                    arg,
                )
                return None
            terms.append(term)
        return Atom(predicate, tuple(terms))

    def _is_subtype(self, child: str, parent: str) -> bool:
        current: str | None = child
        while current is not None:
            if current == parent:
                return True
            current = self.types.get(current)
        return False


def parse_domain(text: str, path: str | None = None) -> tuple[Domain | None, list[Issue]]:
    """Parse domain text; returns the domain, or None with the issues that prevented it."""
    reader = _DomainReader(text)
    try:
        domain = reader.read(path)
    except Exception as error:  # a bug here must not look like a broken domain
        return None, [Issue(kinds.INTERNAL_ERROR, f"internal error in the domain reader: {type(error).__name__}: {error}")]
    return domain, reader.issues
