"""Clauses that say how things are: checked against the scene, and remembered for "there" and "it".

"there is a tomato on the plate", "the tomato is on the plate", "the plate holds the tomato":
no goal; a statement the scene contradicts is refused, since it may be a request said as a fact.
"""

from __future__ import annotations

from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.interpreter.rules.reading.context import ClauseContext, names_of, one_place, text_of
from vilain_tamp.interpreter.rules.reading.frames import Evict, Frame
from vilain_tamp.interpreter.rules.reading.shapes import Shape
from vilain_tamp.interpreter.rules.reading.units import IN_WAY
from vilain_tamp.interpreter.rules.reading.words import SLICE

__all__ = ["exist_frames", "statement_frames"]


def exist_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    """"there is a tomato on the plate": a statement about the scene, checked; no goal."""
    frames: list[Frame] = []
    for group in shape.groups:
        items = names_of(group.items, context)
        for place in group.dests:
            where = one_place(place, context)
            for name in items:
                now = context.view.locations_of_items.get(name)
                if now != where:
                    context.note(f"the instruction says there is {name} at {where}, but the scene has it at {now}")
            context.memory.place = where
        if any(marker.kind == IN_WAY for marker in group.markers):
            frames.append(Evict(time, text_of(group), items, stated=True))
        context.memory.items = list(items)
    return frames


def statement_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    """"the tomato is on the plate", "the plate holds the tomato": checked against the scene; a
    statement the scene contradicts is refused (it may be a request said as a fact)."""
    pairs: list[tuple[str, str, str]] = []
    located = [mention for group in shape.subject for mention in group.items
               if mention.names_locations(context.view.objects)]
    for group in shape.all_groups():
        items = [name for name in names_of(group.items, context) if context.view.objects.get(name) != "location"]
        places = [one_place(place, context) for place in group.dests]
        if located and not places:
            places = [context.get(located[0]).names[0]]
        pairs += [(name, where, text_of(group)) for name in items for where in places]
    if shape.main is not None and shape.main.verb_of().frame == SLICE or not pairs and shape.free is None:
        raise InstructionError(f"'{shape.main.text if shape.main else text_of(shape.all_groups()[0])}': the reader takes "
                               "requests, not statements of how things are; say what should happen ('slice the "
                               "carrot', 'put the apple on the plate')", words=shape.main.text if shape.main else None)
    for name, where, text in pairs:
        now = context.view.locations_of_items.get(name)
        if now != where:
            raise InstructionError(f"'{text}' says the {name} is at the {where}, but the scene has it at the {now}; "
                                   f"to move it there, say 'put the {name} on the {where}'", words=text)
        context.note(f"the instruction says the {name} is at the {where}, as the scene shows; no goal")
    if shape.free is not None:
        place = context.get(shape.free).names[0]
        on_it = [name for name, at in context.view.locations_of_items.items() if at == place]
        if on_it:
            raise InstructionError(f"'{shape.free.text}' is said to be empty, but the scene has {', '.join(on_it)} on "
                                   "it; to clear it, say where those should go", words=shape.free.text)
    return []
