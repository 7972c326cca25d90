"""Ways to name an object in a scene that mean that object and no other.

An item by its name ("the apple") or, when it is the only one of its kind, its category ("the
fruit"); a location by its name ("the cutting board"), a numbered one by ordinal or number ("the
second plate", "plate 2"), one of two of a kind by its side in the camera image ("the plate on
the right", "the left plate", "the right-hand plate") when the two are clearly apart, or by
relation: "the other plate" when the item stands on its sibling, "the empty plate" when only it
is free. Each reference says its kind, so the corpus can report which kinds it covers.
"""

from __future__ import annotations

from dataclasses import dataclass

from vilain_tamp.interpreter.rules.lexicon import InstructionError, _split_number
from vilain_tamp.interpreter.rules.phrasing.setting import Setting
from vilain_tamp.interpreter.rules.reading.positions import by_side

__all__ = ["Reference", "item_references", "place_references", "spoken"]

_ORDINAL_WORDS = {2: "second", 3: "third", 4: "fourth"}
_NUMBER_WORDS = {2: "two", 3: "three", 4: "four"}


@dataclass(frozen=True)
class Reference:
    text: str  # with its article: "the plate on the right"
    kind: str  # "name", "category", "ordinal", "number", "side", "relation"


def spoken(name: str) -> str:
    """How a person says an object's name: "cutting board", "second plate"."""
    base, number = _split_number(name.lower())
    words = base.replace("_", " ")
    return f"{_ORDINAL_WORDS[number]} {words}" if number in _ORDINAL_WORDS else words


def item_references(name: str, setting: Setting) -> list[Reference]:
    references = [Reference(f"the {spoken(name)}", "name")]
    category = setting.categories.get(name)
    if category and [other for other, of in setting.categories.items() if of == category] == [name]:
        references.append(Reference(f"the {category}", "category"))
    return references


def place_references(name: str, setting: Setting, item: str | None = None) -> list[Reference]:
    """References to location `name`; `item` is what goes there (for "the other plate")."""
    base, number = _split_number(name.lower())
    words = base.replace("_", " ")
    references = [Reference(f"the {spoken(name)}", "ordinal" if number in _ORDINAL_WORDS else "name")]
    if number is not None:
        references.append(Reference(f"{words} {number}", "number"))
        if number in _NUMBER_WORDS:
            references.append(Reference(f"{words} {_NUMBER_WORDS[number]}", "number"))
    family = [other for other in setting.of_kind("location") if _split_number(other.lower())[0] == base]
    if len(family) == 2:
        sibling = next(other for other in family if other != name)
        side = _side(name, family, setting)
        if side is not None:
            references += [Reference(f"the {side} {words}", "side"), Reference(f"the {words} on the {side}", "side"),
                           Reference(f"the {side}-hand {words}", "side")]
        if item is not None and setting.locations_of_items.get(item) == sibling:
            references.append(Reference(f"the other {words}", "relation"))
        occupied = set(setting.locations_of_items.values())
        if name not in occupied and sibling in occupied:
            references.append(Reference(f"the empty {words}", "relation"))
    return references


def _side(name: str, family: list[str], setting: Setting) -> str | None:
    for side in ("left", "right"):
        try:
            if by_side(family, side, setting.places, name) == name:
                return side
        except InstructionError:
            return None
    return None
