"""Case-insensitive names and "did you mean" suggestions.

PDDL is case-insensitive, so `handempty`, `HANDEMPTY` and `HandEmpty` are one predicate; we keep
the spelling of the declaration (the canonical name) and look names up by their lower-case key.
Suggestions pick the closest canonical name, so that a model that wrote `HandEmtpy` is told
`HandEmpty`.
"""

from __future__ import annotations

import difflib
import re
import unicodedata
from typing import Iterable, Mapping

NAME_PATTERN = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
VARIABLE_PATTERN = re.compile(r"\?[A-Za-z][A-Za-z0-9_\-]*\Z")
NUMBER_PATTERN = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?\Z")


def is_name(token: str) -> bool:
    """A PDDL name: an ASCII letter, then letters, digits, '-' or '_'."""
    return NAME_PATTERN.match(token) is not None


def is_variable(token: str) -> bool:
    return VARIABLE_PATTERN.match(token) is not None


def is_number(token: str) -> bool:
    return NUMBER_PATTERN.match(token) is not None


def key(name: str) -> str:
    """The lookup key of a name (PDDL compares names case-insensitively)."""
    return name.lower()


def index(names: Iterable[str]) -> dict[str, str]:
    """Map lookup keys to canonical spellings; the first declaration wins."""
    table: dict[str, str] = {}
    for name in names:
        table.setdefault(key(name), name)
    return table


def lookup(table: Mapping[str, str], name: str) -> str | None:
    """The canonical spelling of `name` in an `index` table, or None."""
    return table.get(key(name))


def closest(name: str, candidates: Iterable[str], cutoff: float = 0.6) -> str | None:
    """The candidate closest to `name` (case-insensitively), or None if none is close enough.

    Deterministic: ties go to the candidate listed first. Cheap upper bounds on the similarity
    are tried before the full comparison, so that a long candidate list stays fast.
    """
    wanted = key(name)
    # Also compare with the ASCII letters alone, so that 'cucumbér' still finds 'cucumber'.
    variants = [wanted]
    ascii_only = re.sub(r"[^a-z0-9_\-]", "", wanted)
    if ascii_only and ascii_only != wanted:
        variants.append(ascii_only)
    matchers = []
    for variant in variants:
        matcher = difflib.SequenceMatcher()
        matcher.set_seq2(variant)  # SequenceMatcher caches information about the second sequence
        matchers.append(matcher)
    best: tuple[float, str] | None = None
    seen: set[str] = set()
    for canonical in candidates:
        candidate_key = key(canonical)
        if candidate_key in seen:
            continue
        seen.add(candidate_key)
        for matcher in matchers:
            matcher.set_seq1(candidate_key)
            if matcher.real_quick_ratio() < cutoff or matcher.quick_ratio() < cutoff:
                continue
            score = matcher.ratio()
            if score >= cutoff and (best is None or score > best[0]):
                best = (score, canonical)
    return best[1] if best else None


def odd_characters(token: str) -> str:
    """Why a token is not a name, for messages: `' (it contains U+00A0 NO-BREAK SPACE)'`.

    Invisible or look-alike characters (no-break spaces, zero-width spaces, accents, curly quotes)
    are the usual reason a model's name fails, and are invisible when the token is just quoted.
    """
    odd: list[str] = []
    for char in token:
        if char.isascii() and (char.isalnum() or char in "_-?:"):
            continue
        label = f"U+{ord(char):04X} {unicodedata.name(char, 'UNNAMED')}" if not char.isascii() else repr(char)
        if label not in odd:
            odd.append(label)
    return f" (it contains {', '.join(odd[:3])})" if odd else ""
