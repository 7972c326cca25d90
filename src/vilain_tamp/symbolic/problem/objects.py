"""Reading the :objects section: names, their types, and clashes with the domain's own names.

Part of the strict problem reader (see `reader`); it fills the table of declared
objects and types that the facts of :init and :goal are checked against.
"""

from __future__ import annotations

from vilain_tamp.symbolic import issues as kinds, names
from vilain_tamp.symbolic.domain_value import ROOT_TYPE
from vilain_tamp.symbolic.problem.reader_state import ReaderState, listing
from vilain_tamp.symbolic.problem.syntax import MAX_ISSUES, RESERVED_WORDS
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol
from vilain_tamp.symbolic.typed_list import split_typed_list


class ObjectsReader(ReaderState):
    """The :objects part of the problem reader."""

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
                    f"{self.domain.name}: {listing(type_names[1:])}",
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
                f"'{name.text}' one of its types: {listing(type_names[1:])}",
                node,
            )
            return None
        if canonical is None:
            self.issue(
                kinds.UNDECLARED_TYPE,
                f"type '{node.text}' is not declared in domain {self.domain.name}; its types are "
                f"{listing(type_names)}",
                node,
                names.closest(node.text, type_names),
            )
        return canonical
