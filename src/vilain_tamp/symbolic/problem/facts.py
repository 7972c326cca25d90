"""Reading one fact: a known predicate, the right number of declared objects of fitting types.

Part of the strict problem reader (see `reader`); :init and :goal both read their
facts here, so a fact is held to the same rules wherever it appears.
"""

from __future__ import annotations

from vilain_tamp.symbolic import issues as kinds, names
from vilain_tamp.symbolic.domain_value import TypedParam
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem.reader_state import ReaderState, listing
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol


class FactReader(ReaderState):
    """The fact-level part of the problem reader."""

    def _atom(self, node: SList, section: str) -> Atom | None:
        head = node.items[0]
        assert isinstance(head, Symbol)
        predicates = self.domain.predicates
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
            known = "" if suggestion else f"; its predicates are {listing(list(predicates))}"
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
            known = "" if suggestion else f"; declared objects: {listing(declared) or 'none'}"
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
        candidates = f" ({param.type} objects: {listing(fitting)})" if fitting else ""
        self.issue(
            kinds.TYPE_MISMATCH,
            f"'{obj}' is a {obj_type}, but argument {position + 1} ({param.name}) of {predicate} must be "
            f"a {param.type}{candidates}",
            arg,
        )
        return False
