"""Which locations an instruction names: the test that decides whether a goal location may move.

A goal may only be moved to another location when the instruction leaves the location open.
This reads the instruction with the goal reader's tokenizer and vocabulary (its spellings of
object names, "cutting board", "second plate", "plate 2"), so the two agree on what a word names.
A location counts as named when a phrase spells it and, if it has numbered siblings (plate,
plate2), the phrase is definite ("the plate", not "a plate" or "another plate"); an indefinite
phrase only tells the family ("a plate": any plate will do). A family picked by side or content
("the plate on the right", "the plate with the tomato") counts as named whole: the reader chose
one member by where it is, which this word check cannot tell, so no member may be swapped.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

from vilain_tamp.interpreter.rules.goal import (
    ALIASES,
    FREE_WORDS,
    INDEFINITE,
    NUMBER_NAMES,
    ORDINALS,
    OTHER_WORDS,
    POSITIONS,
    tokenize,
)

__all__ = ["LocationWords", "family_of", "location_words"]

_NON_SPECIFIC = INDEFINITE | OTHER_WORDS | FREE_WORDS | {"another"}
#: words that pick one of a family by where it is or what it holds ("the left plate", "the plate with
#: the tomato", "the right-hand one"): the reader resolved it to one member, so none of the family
#: may be swapped for another
_PLACING_WORDS = frozenset(POSITIONS) | {"one", "with", "holding", "has", "holds"}
_NUMBER_TOKENS = frozenset(str(n) for n in range(10)) | frozenset(NUMBER_NAMES.values()) | {"number"}


@dataclass(frozen=True)
class LocationWords:
    """The locations an instruction names, and the families it mentions without naming one."""

    named: frozenset[str]
    families: frozenset[str]


def family_of(name: str) -> str:
    """'plate2' -> 'plate', 'bowl_3' -> 'bowl', 'tray' -> 'tray' (the reader's numbering)."""
    stem = name.lower().rstrip("0123456789")
    return stem.rstrip("_") if stem and stem != name.lower() else name.lower()


def _number(name: str) -> int | None:
    digits = name[len(name.rstrip("0123456789")):]
    return int(digits) if digits and name.rstrip("0123456789") else None


def _forms(name: str, numbered_siblings: bool, names: Sequence[str]) -> list[tuple[tuple[str, ...], bool]]:
    """Word sequences spelling `name`, each with whether it is the bare family word (then a following
    number or a preceding ordinal means a sibling, not this one)."""
    lowered = name.lower()
    base_parts = tuple(part for part in family_of(lowered).split("_") if part)
    number = _number(lowered)
    bare = number is None and numbered_siblings
    forms: list[tuple[tuple[str, ...], bool]] = [((lowered,), bare)]
    parts = tuple(part for part in lowered.split("_") if part)
    if number is not None:
        forms.append((base_parts + (str(number),), False))
        forms.append((base_parts + ("number", str(number)), False))
        if number in NUMBER_NAMES:
            forms.append((base_parts + (NUMBER_NAMES[number],), False))
        forms.extend(((word,) + base_parts, False) for word, value in ORDINALS.items() if value == number)
    else:
        if parts != (lowered,):
            forms.append((parts, bare))
        if numbered_siblings:
            forms.append((base_parts + ("1",), False))
            forms.append((base_parts + ("one",), False))
            forms.extend(((word,) + base_parts, False) for word, value in ORDINALS.items() if value == 1)
    last_words = [other.lower().split("_")[-1] for other in names]
    if len(parts) > 1 and last_words.count(parts[-1]) == 1:
        forms.append(((parts[-1],), False))  # "the board" is the cutting board
    forms.extend((words, False) for words, target in ALIASES.items() if target == lowered)
    return forms


def _occurrences(tokens: list[str], words: tuple[str, ...]) -> Iterable[int]:
    for at in range(len(tokens) - len(words) + 1):
        if tuple(tokens[at: at + len(words)]) == words:
            yield at


def location_words(instruction: str, locations: Sequence[str], names: Sequence[str] | None = None) -> LocationWords:
    """What `instruction` says about `locations` (the problem's location names; `names` all its objects)."""
    tokens = tokenize(instruction)
    everything = list(names) if names is not None else list(locations)
    families: dict[str, list[str]] = {}
    for location in locations:
        families.setdefault(family_of(location), []).append(location)
    named: set[str] = set()
    mentioned: set[str] = set()
    for location in locations:
        siblings = families[family_of(location)]
        for words, bare in _forms(location, len(siblings) > 1, everything):
            for at in _occurrences(tokens, words):
                before = tokens[at - 1] if at > 0 else ""
                after = tokens[at + len(words)] if at + len(words) < len(tokens) else ""
                if bare and (before in ORDINALS or after in _NUMBER_TOKENS):
                    continue
                if len(siblings) > 1 and before in _NON_SPECIFIC:
                    mentioned.add(family_of(location))
                else:
                    named.add(location)
    placed = bool(_PLACING_WORDS.intersection(tokens))
    for family, members in families.items():
        parts = tuple(family.split("_"))
        plural = parts[:-1] + (parts[-1] + ("es" if parts[-1].endswith(("s", "x", "ch", "sh", "o")) else "s"),)
        said = any(next(iter(_occurrences(tokens, words)), None) is not None for words in (parts, plural))
        if len(members) > 1 and said and placed:
            named.update(members)  # "the plate on the right": one of them, picked by where it is
        elif len(members) > 1 and said:
            mentioned.add(family)
    return LocationWords(frozenset(named), frozenset(mentioned))
