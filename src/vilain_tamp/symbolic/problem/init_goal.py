"""Reading the :init and :goal sections: plain facts, and a conjunction of (negated) facts.

Part of the strict problem reader (see `reader`); what PDDL allows but our planner
setting does not (numeric fluents, quantifiers, negation in :init) is named as unsupported.
"""

from __future__ import annotations

from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.facts import FactReader
from vilain_tamp.symbolic.problem.syntax import CONNECTIVES, GOAL_FORM
from vilain_tamp.symbolic.sexpr import Node, SList


class InitGoalReader(FactReader):
    """The :init and :goal part of the problem reader."""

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
                f"'{node.head_text}' is not supported in :goal; the goal must be a conjunction of facts "
                f"and negated facts, like {GOAL_FORM}",
                node,
            )
            return None
        atom = self._atom(node, ":goal")
        return Literal(atom) if atom is not None else None
