"""A clause being read: its resolved mentions, and the questions every frame builder asks of them.

What the items of a group are (said or elided), which are meant as slices, the one place a
phrase names, a group's destination (an earlier "on the tray" where the items stand says where
they are), and which groups the clause acts on (its theme).
"""

from __future__ import annotations

from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.interpreter.rules.reading.mentions import Mention
from vilain_tamp.interpreter.rules.reading.references import Memory, Resolved, SceneView, check_role
from vilain_tamp.interpreter.rules.reading.shapes import Group, Place, Shape
from vilain_tamp.interpreter.rules.reading.units import SOURCE
from vilain_tamp.interpreter.rules.reading.words import GERUND, PARTICIPLE

__all__ = ["ClauseContext", "Elided", "check_sources", "destination", "items_of", "names_of", "one_place", "sliced_of",
           "text_of", "theme"]


class ClauseContext:
    """The scene, what was said before, and where the clause's notes go."""

    def __init__(self, view: SceneView, memory: Memory, notes: list[str]) -> None:
        self.view, self.memory, self.notes = view, memory, notes
        self.resolved: dict[int, Resolved] = {}  # by mention start

    def note(self, text: str) -> None:
        if text not in self.notes:
            self.notes.append(text)

    def get(self, mention: Mention) -> Resolved:
        return self.resolved[mention.start]


def names_of(mentions: list[Mention], context: ClauseContext) -> tuple[str, ...]:
    names: list[str] = []
    for mention in mentions:
        names += [name for name in context.get(mention).names if name not in names]
    return tuple(names)


def sliced_of(group: Group, shape: Shape, context: ClauseContext) -> frozenset[str]:
    """The items of a group meant as their slices ("the cucumber slices", "apple and banana slices")."""
    if shape.secondary_sliced:
        return frozenset(names_of(group.items, context))
    marked = {name for mention in group.items if context.get(mention).sliced for name in context.get(mention).names}
    last = group.items[-1] if group.items else None
    if last is not None and last.sliced and last.head is not None and all(not m.det.any for m in group.items):
        marked |= set(names_of(group.items, context))  # "apple and banana slices": the slices of both
    return frozenset(marked)


def one_place(place: Place, context: ClauseContext) -> str:
    names = context.get(place.mention).names
    if len(names) != 1:
        raise InstructionError(f"'{place.mention.text}' names {len(names)} locations; say which one to use",
                               words=place.mention.text)
    return names[0]


def check_sources(group: Group, context: ClauseContext) -> None:
    """"from the tray", "that is on the tray": where the items are now; a disagreement is noted."""
    items = names_of(group.items, context)
    for place in group.places:
        if place.kind != SOURCE:
            continue
        where = one_place(place, context)
        for name in items:
            now = context.view.locations_of_items.get(name)
            if now is not None and now != where:
                context.note(f"the instruction says {name} is at {place.mention.text}, but the scene has it at {now}")


def destination(group: Group, items: tuple[str, ...], context: ClauseContext) -> str | None:
    """The group's destination: its last place to go; an earlier "on the tray" where the items
    already stand says where they are ("move the apple on the tray to the plate")."""
    dests = group.dests
    if not dests:
        return None
    *earlier, last = dests
    for place in earlier:
        where = one_place(place, context)
        if not items or any(context.view.locations_of_items.get(name) != where for name in items):
            raise InstructionError(f"'{place.mention.text}' and '{last.mention.text}' give two places for "
                                   f"{', '.join(items) or 'it'}; say where it should go", words=place.mention.text)
        context.note(f"'{place.prep} {place.mention.text}' says where {', '.join(items)} stands now")
    return one_place(last, context)


def theme(shape: Shape, context: ClauseContext) -> list[Group]:
    """The groups whose items the clause acts on: the subject's for a verb whose subject is what
    moves ("the carrot goes on the plate and the cucumber in the bowl", "the apple must be placed
    ..."), else the objects after the verb, else the subject, else the items last mentioned
    (ellipsis: "... sliced and served in the bowl"). Places said apart ("on the plate, put the
    apple") join the one group that has none."""
    main = shape.main
    subject_theme = main is None or main.verb_of().intransitive or main.verb_of().form == PARTICIPLE or (
        main.verb_of().form == GERUND and shape.declarative)
    before = [group for group in shape.subject if group.items]
    after = [group for group in shape.groups if group.items]
    groups = before + after if subject_theme and before else after or before
    loose = [group for group in shape.subject + shape.groups if not group.items]
    if groups:
        homeless = [group for group in groups if not group.dests]
        if loose and len(homeless) == 1:
            homeless[0].places[:0] = [place for group in loose for place in group.places]
            homeless[0].markers += [marker for group in loose for marker in group.markers]
        return groups
    memory = context.memory
    if not memory.items:
        return []
    elided = Group(places=[place for group in loose for place in group.places],
                   markers=[marker for group in loose for marker in group.markers])
    context.note(f"'{main.text if main else 'it'}' acts on what was named before: {', '.join(memory.items)}")
    return [Elided(elided, tuple(memory.items))]


class Elided(Group):
    """A group whose items were not said again: they are the ones last mentioned."""

    def __init__(self, group: Group, names: tuple[str, ...]) -> None:
        super().__init__([], group.places, group.markers)
        self.names = names


def items_of(group: Group, context: ClauseContext, role: str) -> tuple[str, ...]:
    if isinstance(group, Elided):
        for name in group.names:
            check_role(context.view, name, role, name)
        return group.names
    return names_of(group.items, context)


def text_of(group: Group) -> str:
    return " and ".join(mention.text for mention in group.items)
