"""PDDL typed lists (`a_bot b_bot - robot knife - tool`), shared by domain and problem readers.

`:objects`, `:constants`, `:types` and `:parameters` all use this form; splitting it in one place
keeps the complaints about it (a dangling `-`, a list where a name belongs) identical everywhere.
"""

from __future__ import annotations

from dataclasses import dataclass

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol, source_of


@dataclass
class TypedEntry:
    """One declared name with the type node written for it (None when no `- type` followed)."""

    name: Symbol
    type: Node | None
    dangling: bool = False  # a '-' with nothing after it was already reported for this entry


def split_typed_list(items: list[Node], text: str, what: str) -> tuple[list[TypedEntry], list[Issue]]:
    """Split `names - type names - type ...`; `what` names the entries in messages ("object")."""
    entries: list[TypedEntry] = []
    issues: list[Issue] = []
    pending: list[Symbol] = []
    position = 0
    while position < len(items):
        item = items[position]
        if isinstance(item, SList):
            issues.append(
                Issue(
                    kinds.SYNTAX,
                    f"unexpected list {source_of(item, text)} among the {what} names; "
                    f"expected names followed by '- type'",
                    item.line,
                    item.column,
                    source_of(item, text),
                )
            )
            position += 1
            continue
        if item.text != "-":
            pending.append(item)
            position += 1
            continue
        if not pending:
            issues.append(
                Issue(
                    kinds.SYNTAX,
                    f"'-' must follow one or more {what} names and precede their type",
                    item.line,
                    item.column,
                    "-",
                )
            )
        if position + 1 >= len(items):
            issues.append(
                Issue(
                    kinds.SYNTAX,
                    f"expected a type after '-' at the end of the {what} list",
                    item.line,
                    item.column,
                    "-",
                )
            )
            type_node: Node | None = None
        else:
            type_node = items[position + 1]
        entries.extend(TypedEntry(name, type_node, type_node is None) for name in pending)
        pending = []
        position += 2
    entries.extend(TypedEntry(name, None) for name in pending)
    return entries, issues
