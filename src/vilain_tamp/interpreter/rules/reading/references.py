"""What a mention means in this scene: names, categories, ordinals, sides, relations, coreference.

A mention is resolved when the reader reaches it, in the order of the text, so "it" and "the
slices" mean what came before: the items last named (`Memory.items`), the food last sliced, the
place last named ("there", "on it"). A family or category is narrowed by what the phrase says,
each step checked against the scene: an ordinal ("the second plate": plate2), "other" (not one in
use or just named), "empty", description words from the knowledge ("the orange vegetable"), a side
in the image ("the plate on the right", positions.py), what a place holds ("the plate with the
tomato") and where an item stands ("the apple on the tray"). What is left must be one object
unless the phrase is plural; an indefinite phrase ("a plate") may choose, and says so in a note;
anything else ambiguous is refused with the candidates.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from vilain_tamp.interpreter.rules.lexicon import ITEM_TYPES, InstructionError, _Entry, _Lexicon, _split_number
from vilain_tamp.interpreter.rules.reading.mentions import Mention
from vilain_tamp.interpreter.rules.reading.positions import by_side
from vilain_tamp.interpreter.rules.reading.words import FREE_WORDS, ORDINALS, OTHER_WORDS
from vilain_tamp.world.camera_view import ImagePlace

__all__ = ["ITEM", "FOOD", "LOCATION", "ANY", "Memory", "Resolved", "SceneView", "resolve", "check_role"]

ITEM, FOOD, LOCATION, ANY = "item", "food", "location", "any"


@dataclass(frozen=True)
class SceneView:
    """What the reader knows of the scene: objects and kinds, where items stand, image places."""

    objects: Mapping[str, str]
    lexicon: _Lexicon
    locations_of_items: Mapping[str, str] = field(default_factory=dict)
    places: Mapping[str, ImagePlace] | None = None
    workspaces: frozenset[str] = frozenset({"cutting_board"})  # where slicing happens

    def occupied(self) -> set[str]:
        return set(self.locations_of_items.values())

    def listing(self) -> str:
        groups: dict[str, list[str]] = {}
        for name, kind in self.objects.items():
            if kind != "robot":
                groups.setdefault("locations" if kind == "location" else "items", []).append(name)
        return "; ".join(f"{group}: {', '.join(names)}" for group, names in groups.items())


@dataclass
class Memory:
    """What earlier words referred to, for pronouns, "the slices", "there", "the other one"."""

    items: list[str] = field(default_factory=list)  # the last group of items
    sliced: list[str] = field(default_factory=list)  # the foods last sliced
    place: str | None = None  # the place last named
    entries: dict[str, _Entry] = field(default_factory=dict)  # role -> head of the last phrase of that role
    mentions: list[str] = field(default_factory=list)  # every object named so far, first mention first
    clause_items: list[str] = field(default_factory=list)  # the items of the clause whose place is read

    def mention(self, names: tuple[str, ...]) -> None:
        for name in names:
            if name not in self.mentions:
                self.mentions.append(name)


@dataclass(frozen=True)
class Resolved:
    """The objects a mention means, whether it means their slices, and the choices made (notes)."""

    names: tuple[str, ...]
    sliced: bool
    text: str
    notes: tuple[str, ...] = ()


def fits(view: SceneView, name: str, role: str) -> bool:
    kind = view.objects.get(name)
    if role == LOCATION:
        return kind == "location"
    if role == FOOD:
        return kind == "food"
    if role == ITEM:
        return kind in ITEM_TYPES
    return kind in ITEM_TYPES or kind == "location"


def check_role(view: SceneView, name: str, role: str, words: str) -> None:
    if fits(view, name, role):
        return
    need = {ITEM: "an item (a food or a tool) to move", FOOD: "a food", LOCATION: "a location to put things at",
            ANY: "an item or a location"}[role]
    raise InstructionError(f"'{words}' is {name}, a {view.objects.get(name)}, but the instruction needs {need} there",
                           words=words)


def expect_object(view: SceneView, role: str) -> str:
    fitting = [name for name in view.objects if fits(view, name, role)]
    what = {ITEM: "an item", FOOD: "a food", LOCATION: "a location", ANY: "an item or a location"}[role]
    return f"{what} of the scene ({', '.join(fitting) or 'none'})"


def resolve(mention: Mention, role: str, view: SceneView, memory: Memory) -> Resolved:
    """The objects `mention` means in the role it plays (ITEM, FOOD, LOCATION or ANY)."""
    if mention.pronoun in ("it", "there"):
        return _antecedent(mention, LOCATION if mention.pronoun == "there" else role, view, memory)
    if mention.pronoun == "slices":
        names = memory.sliced or memory.items
        if not names:
            raise InstructionError(f"'{mention.text}' has nothing to refer to: say which food to slice first, e.g. "
                                   "'slice the cucumber and put the slices in the bowl'", words=mention.text)
        return Resolved(tuple(names), True, mention.text, (f"'{mention.text}' means the slices of {', '.join(names)}",))
    if mention.of is not None:
        inner = resolve(mention.of, FOOD, view, memory)
        return Resolved(inner.names, True, mention.text, inner.notes)
    entry = mention.head
    if mention.pronoun == "one":
        entry = memory.entries.get(role) or memory.entries.get(ANY)
        if entry is None:
            raise InstructionError(f"'{mention.text}' has nothing to refer to: say what it is ('the left plate')",
                                   words=mention.text)
        if entry.kind == "object":  # "the plate ... the other one": the plate's family
            base = _split_number(entry.names[0].lower())[0]
            entry = _Entry("family", tuple(view.lexicon.families.get(base, list(entry.names))), base)
    assert entry is not None, "a mention without head or pronoun is refused by the reader"
    names, notes = _narrow(mention, entry, role, view, memory)
    memory.entries[role] = entry
    return Resolved(tuple(names), mention.sliced, mention.text, tuple(notes))


def _antecedent(mention: Mention, role: str, view: SceneView, memory: Memory) -> Resolved:
    words = mention.text
    if role == LOCATION:
        if memory.place is None:
            raise InstructionError(f"'{words}' has nothing to refer to: name the place first, e.g. 'clear the plate and "
                                   "put the apple on it'", words=words)
        return Resolved((memory.place,), False, words, (f"'{words}' refers to {memory.place}",))
    if not memory.items:
        raise InstructionError(f"'{words}' has nothing to refer to: name the object first, e.g. 'slice the cucumber "
                               "and serve it in the bowl'", words=words)
    names = list(memory.items)
    count = mention.det.count
    if count is not None and len(names) != count:
        raise InstructionError(f"'{words}' refers to {len(names)} object(s) ({', '.join(names)}), not {count}",
                               words=words)
    for name in names:
        check_role(view, name, role, words)
    note = (f"'it' refers to the {len(names)} objects just mentioned ({', '.join(names)})" if words == "it"
            and len(names) > 1 else f"'{words}' refers to {', '.join(names)}")
    return Resolved(tuple(names), False, words, (note,))


def _narrow(mention: Mention, entry: _Entry, role: str, view: SceneView, memory: Memory) -> tuple[list[str], list[str]]:
    words = mention.text
    notes: list[str] = []
    if entry.kind == "absent":
        raise InstructionError(f"the instruction mentions '{words}' ({entry.names[0]}), which is not in the scene; "
                               f"the scene has {view.listing()}", words=words)
    modifiers = mention.modifiers
    ordinal = next((ORDINALS[word] for word in modifiers if word in ORDINALS), None)
    other = mention.det.other or any(word in OTHER_WORDS for word in modifiers)
    free = any(word in FREE_WORDS for word in modifiers)
    described = [word for word in modifiers if word in view.lexicon.modifiers and word not in ORDINALS]
    refined = bool(ordinal or other or free or mention.sides or mention.holding or mention.standing)
    if entry.kind == "object":
        name = entry.names[0]
        if not refined:
            check_role(view, name, role, words)
            unmatched = [word for word in described if word not in view.lexicon.descriptions.get(name, ())]
            if unmatched:
                notes.append(f"'{' '.join(unmatched)}' is not in the description of {name}; read '{words}' as {name}")
            return [name], notes
        base = _split_number(name.lower())[0]
        candidates = list(view.lexicon.families.get(base, [name]))
        label = base
        if mention.standing and not (ordinal or other or free or mention.sides or mention.holding):
            candidates = [name]  # "the apple on the tray": a check of where the apple is, not a choice
    else:
        candidates = list(entry.names)
        label = entry.label
    fitting = [name for name in candidates if fits(view, name, role)]
    if not fitting:
        if candidates:
            check_role(view, candidates[0], role, words)
        raise InstructionError(f"'{words}': the scene has no {label}; the scene has {view.listing()}", words=words)
    if ordinal is not None:
        numbered = [name for name in fitting if (_split_number(name.lower())[1] or 1) == ordinal]
        if not numbered:
            raise InstructionError(f"'{words}': there is no {label} number {ordinal}; the scene has {', '.join(fitting)}",
                                   words=words)
        fitting = numbered
    shown = f"'{words}'"
    if other:
        fitting, shown = _other(fitting, role, view, memory, words, label)
    if free:
        empty = [name for name in fitting if name not in view.occupied()]
        if not empty:
            raise InstructionError(f"'{words}': every {label} is occupied ({', '.join(fitting)})", words=words)
        fitting = empty
    for word in described:
        matching = [name for name in fitting if word in view.lexicon.descriptions.get(name, ())]
        if not matching:
            raise InstructionError(f"'{words}': no {label} of the scene is described as '{word}' (candidates: "
                                   f"{', '.join(fitting)})", words=words)
        fitting = matching
    fitting = _where(mention, fitting, view, memory, words, label, notes)
    for side in mention.sides:
        fitting = [by_side(fitting, side, view.places, words)]
        notes.append(f"'{words}' is {fitting[0]}, the one on the {side} of the camera image")
    plural = entry.plural or mention.det.plural
    if plural:
        if mention.det.count is not None and len(fitting) != mention.det.count:
            raise InstructionError(f"'{words}' asks for {mention.det.count} {label}s, but the scene has {len(fitting)}: "
                                   f"{', '.join(fitting)}", words=words)
        if entry.kind != "object":
            notes.append(f"'{words}' means {', '.join(fitting)}")
        return fitting, notes
    if len(fitting) == 1:
        if (entry.kind != "object" or refined) and not mention.sides:
            notes.append(f"{shown} means {fitting[0]}")
        return fitting, notes
    if mention.det.indefinite:
        chosen = next((name for name in fitting if name not in view.occupied()), fitting[0])
        notes.append(f"'{words}' could be any of {', '.join(fitting)}; chose {chosen}")
        return [chosen], notes
    raise InstructionError(f"'{words}' is ambiguous: the scene has {len(fitting)} {label}s ({', '.join(fitting)}); "
                           "name one of them", words=words)


def _other(fitting: list[str], role: str, view: SceneView, memory: Memory, words: str,
           label: str) -> tuple[list[str], str]:
    """"the other plate": not one named before, used by the clause's items, or (for a place) in use."""
    in_use = {view.locations_of_items[name] for name in memory.clause_items if name in view.locations_of_items}
    excluded = [name for name in fitting if name in memory.mentions or name in in_use or name in memory.clause_items]
    remaining = [name for name in fitting if name not in excluded]
    if not remaining:
        raise InstructionError(f"'{words}': there is no other {label} than {', '.join(excluded) or 'the ones mentioned'}",
                               words=words)
    if len(remaining) > 1 and role == LOCATION:  # "the other plate": not the one in use
        unused = [name for name in remaining if name not in view.occupied()]
        if len(unused) == 1:
            excluded += [name for name in remaining if name in view.occupied()]
            remaining = unused
    shown = f"'{words}' (not {', '.join(excluded)})" if excluded else f"'{words}'"
    return remaining, shown


def _where(mention: Mention, fitting: list[str], view: SceneView, memory: Memory, words: str, label: str,
           notes: list[str]) -> list[str]:
    """Narrow by what a place holds ("with the tomato") or where an item stands ("on the tray")."""
    if mention.holding is not None:
        held = resolve(mention.holding, ITEM, view, memory)
        places = {view.locations_of_items.get(name) for name in held.names}
        matching = [name for name in fitting if name in places]
        if not matching:
            raise InstructionError(f"'{words}': no {label} holds {', '.join(held.names)} (the scene has it at "
                                   f"{', '.join(sorted(str(p) for p in places))})", words=words)
        fitting = matching
    if mention.standing is not None:
        where = resolve(mention.standing, LOCATION, view, memory)
        matching = [name for name in fitting if view.locations_of_items.get(name) in where.names]
        if not matching and len(fitting) == 1:
            notes.append(f"the instruction says {fitting[0]} is at {where.text}, but the scene has it at "
                         f"{view.locations_of_items.get(fitting[0])}")
            return fitting
        if not matching:
            raise InstructionError(f"'{words}': no {label} stands at {', '.join(where.names)}", words=words)
        fitting = matching
    return fitting
