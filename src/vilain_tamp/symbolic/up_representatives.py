"""The text unified-planning's cross-check reads: the problem with its repetitions blanked out.

unified-planning's reader is linear but slow, about 1.3 ms per initial fact (its pyparsing
grammar and expression building): a 0.94 MB problem with 40,000 facts, within the input limit,
took a minute to cross-check. Its verdict on such a problem is decided by far fewer facts.

unified-planning reads each fact of :init on its own: a flat fact `(p a b)` resolves `p` to a
predicate and each argument to an object (or a constant), and type-checks the arguments; whether
that succeeds depends on the predicate, the written separators and the *types* of the objects,
not on which objects of those types they are. So, once our reader has accepted a problem, a fact
with the same shape as an earlier one (same text with every object replaced by its type) is
accepted or rejected exactly as that earlier one; and as unified-planning stops at the first
fact it rejects, and that fact is the first of its shape, the earlier ones are the ones that
matter. An object declaration that nothing kept refers to, whose name is no name of the domain
and whose typed-list group keeps another name, would have been added without complaint.

The cross-check therefore reads the text with those facts and declarations replaced by spaces
(newlines kept): same length, same lines and columns, so the positions unified-planning reports
point into the original text. Everything else (every other section, every first fact of a
shape, every comment outside a blanked fact) is read as written.
"""

from __future__ import annotations

import re
from typing import Iterable, Mapping

from vilain_tamp.symbolic.domain_value import Domain
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.sexpr import Node, SList, Symbol

__all__ = ["representative_text"]

_NOT_NEWLINE = re.compile(r"[^\n]+")
_PLAIN_GAP = re.compile(r"[ \n]*")  # blanking it changes nothing, so spans around it merge
_KEPT_LEADING_FACTS = 2  # unified-planning treats a lone `(and ...)` in :init specially; keep two facts


def representative_text(text: str, sections: Mapping[str, SList], problem: Problem, domain: Domain) -> str:
    """`text` (accepted by our reader as `problem`) with repeated facts and unused objects blanked."""
    domain_names = {
        name.lower() for group in (domain.types, domain.predicates, domain.actions, domain.constants) for name in group
    }
    object_types = {
        name.lower(): kind.lower() for name, kind in problem.objects.items() if name.lower() not in domain_names
    }
    blanked: list[tuple[int, int]] = []
    kept: list[Node] = []
    init = sections.get(":init")
    if init is not None:
        seen: set[str] = set()
        for position, fact in enumerate(init.items[1:]):
            shape = _shape(fact, text, object_types)
            if shape is None or position < _KEPT_LEADING_FACTS or shape not in seen:
                if shape is not None:
                    seen.add(shape)
                kept.append(fact)
            else:
                blanked.append((fact.start, fact.end))
    objects = sections.get(":objects")
    if objects is not None:
        others = [section for head, section in sections.items() if head not in (":objects", ":init")]
        referenced = _symbols(kept + others)
        blanked.extend(_unused_declarations(objects, object_types, referenced))
    return _blank(text, sorted(blanked))


def _shape(fact: Node, text: str, object_types: Mapping[str, str]) -> str | None:
    """The fact as unified-planning sees it with each object replaced by its type; None: not flat."""
    if not isinstance(fact, SList) or not fact.closed or not fact.items:
        return None
    pieces: list[str] = []
    last = fact.start
    for position, item in enumerate(fact.items):
        if not isinstance(item, Symbol):
            return None
        pieces.append(text[last : item.start])  # the separators and comments, as written
        kind = object_types.get(item.lower) if position else None
        pieces.append(item.lower if kind is None else "\0" + kind)  # \0 never occurs in accepted text
        last = item.end
    pieces.append(text[last : fact.end])
    return "".join(pieces).lower()


def _symbols(nodes: Iterable[Node]) -> set[str]:
    """The lower-cased symbols anywhere in `nodes`."""
    found: set[str] = set()
    pending = list(nodes)
    while pending:
        node = pending.pop()
        if isinstance(node, Symbol):
            found.add(node.lower)
        else:
            pending.extend(node.items)
    return found


def _unused_declarations(
    section: SList, object_types: Mapping[str, str], referenced: set[str]
) -> list[tuple[int, int]]:
    """Spans of object names that can go: unused, plain, and followed by another name of their group.

    Only a plain `names - type ...` list is thinned; anything else in it keeps every declaration.
    """
    items = section.items[1:]
    if not all(isinstance(item, Symbol) for item in items):
        return []
    symbols = [item for item in items if isinstance(item, Symbol)]
    if any(symbol.text.startswith("-") and symbol.text != "-" for symbol in symbols):
        return []
    spans: list[tuple[int, int]] = []
    for position, symbol in enumerate(symbols):
        is_type = position > 0 and symbols[position - 1].text == "-"
        if is_type or symbol.text == "-" or position + 1 == len(symbols) or symbols[position + 1].text == "-":
            continue  # a type, a dash, or the last name of its group (the group must keep one)
        if symbol.lower in object_types and symbol.lower not in referenced:
            spans.append((symbol.start, symbol.end))
    return spans


def _blank(text: str, spans: list[tuple[int, int]]) -> str:
    """`text` with every span's characters but newlines replaced by spaces."""
    merged: list[list[int]] = []
    for start, end in spans:
        if merged and _PLAIN_GAP.fullmatch(text, merged[-1][1], start):
            merged[-1][1] = end
        else:
            merged.append([start, end])
    pieces: list[str] = []
    last = 0
    for start, end in merged:
        pieces.append(text[last:start])
        pieces.append(_NOT_NEWLINE.sub(lambda match: " " * len(match.group()), text[start:end]))
        last = end
    pieces.append(text[last:])
    return "".join(pieces)
