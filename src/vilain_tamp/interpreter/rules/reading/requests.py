"""Frames of requests, by the kind of verb: hold, slice, serve, clear, evict, keep, move.

Each builder takes the clause's shape (its mentions resolved) and returns the frames it asks for,
or refuses what would otherwise be dropped or guessed: a slicing "on the plate", a move with no
place, "not" before a verb the reader cannot make a goal of.
"""

from __future__ import annotations

from typing import Callable

from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.interpreter.rules.reading.context import (
    ClauseContext,
    check_sources,
    destination,
    items_of,
    names_of,
    one_place,
    sliced_of,
    text_of,
    theme,
)
from vilain_tamp.interpreter.rules.reading.errors import EXPECT_ACTION, EXPECT_DEST, EXPECT_GAP, Unplaced
from vilain_tamp.interpreter.rules.reading.frames import Clear, Evict, Frame, Keep, Move, Serve, Slice
from vilain_tamp.interpreter.rules.reading.references import FOOD, ITEM
from vilain_tamp.interpreter.rules.reading.shapes import Group, Place, Shape
from vilain_tamp.interpreter.rules.reading.units import AWAY_WORD, HERE, IN_WAY
from vilain_tamp.interpreter.rules.reading.words import PARTICIPLE, PICK, SERVE

__all__ = ["clear_frames", "evict_frames", "hold_frames", "keep_frames", "move_frames", "serve_frames", "slice_frames"]


def hold_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    """"the bowl should hold the carrot", "the plate is where the apple goes": the subject is the place."""
    places = [mention for group in shape.subject for mention in group.items]
    if len(places) != 1:
        raise InstructionError("say which one place should hold it", words=shape.main.text if shape.main else None)
    (mention,) = places
    where = one_place(Place("dest", mention, ""), context)
    frames: list[Frame] = []
    for group in shape.groups:
        if not group.items:
            continue
        if group.dests:
            raise InstructionError(f"'{text_of(group)}' gives a second place besides {where}", words=text_of(group))
        items = names_of(group.items, context)
        frames.append(Move(time, text_of(group), items, where, sliced_of(group, shape, context)))
    if not frames:
        raise Unplaced(shape.end, "what it should hold (an item of the scene)")
    return frames


def slice_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    groups = theme(shape, context)
    if not groups:
        raise Unplaced(shape.end, "object:food")
    frames: list[Frame] = []
    main = shape.main_of()  # a slicing: the kind came from the verb
    end_state = main.verb_of().form == PARTICIPLE  # "should end up sliced on the plate", not "slice it on ..."
    later = [verb for verb in shape.verbs[1:]]
    for group in groups:
        foods = items_of(group, context, FOOD)
        check_sources(group, context)
        frames.append(Slice(time, text_of(group) or main.text, foods))
        for place in group.dests:
            where = one_place(place, context)
            if later:
                continue
            if where in context.view.workspaces and not end_state:
                context.note(f"'{place.prep} {place.mention.text}' says how to slice; the domain always slices on the "
                             "workspace with the tool, so it adds no goal")
            elif end_state:
                frames.append(Serve(time + 0.01, place.mention.text, foods, where))
            else:
                raise InstructionError(
                    f"'{main.text} ... {place.prep} {place.mention.text}': slicing is done on the cutting board; to "
                    f"put the slices {place.prep} the {where}, say e.g. 'slice the {foods[0]} and serve it {place.prep} "
                    f"the {where}'", words=place.mention.text)
        for verb in later:
            later_place = destination(group, foods, context)
            if later_place is None:
                raise Unplaced(shape.end, EXPECT_DEST)
            frames.append(Serve(time + 0.01, verb.text, foods, later_place) if verb.verb_of().frame == SERVE
                          else Move(time + 0.01, verb.text, foods, later_place, frozenset(foods)))
    _with_tools(shape, context)
    context.memory.sliced = [name for frame in frames if isinstance(frame, Slice) for name in frame.foods]
    return frames


def serve_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    frames: list[Frame] = []
    for group in theme(shape, context) or [Group()]:
        foods = items_of(group, context, FOOD)
        if not foods:
            raise Unplaced(shape.end, "object:food")
        check_sources(group, context)
        where = destination(group, foods, context)
        if where is None:
            raise Unplaced(shape.end, EXPECT_DEST)
        frames.append(Serve(time, text_of(group), foods, where))
    return frames


def clear_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    """"clear the plate", "make room in the bowl", "clear the tomato off the plate"."""
    frames: list[Frame] = []
    for group in shape.groups:
        names = names_of(group.items, context)
        places = [name for name in names if context.view.objects.get(name) == "location"]
        items = tuple(name for name in names if name not in places)
        if not group.items:  # "make room on the plate"
            frames += [Clear(time, place.mention.text, one_place(place, context), shape.means is not None)
                       for place in group.dests]
        check_sources(group, context)
        frames += [Clear(time, text_of(group), place, shape.means is not None) for place in places]
        if items:
            frames.append(Evict(time, text_of(group), items))
    if not frames:
        raise Unplaced(shape.end, "a place to clear (e.g. 'clear the plate', 'make room on the plate')")
    cleared = [frame.place for frame in frames if isinstance(frame, Clear)]
    for mention in shape.beneficiaries:  # "make room on the plate for the apple": the apple goes there
        if len(cleared) != 1:
            raise InstructionError(f"'for {mention.text}': say which one place it should go to", words=mention.text)
        frames.append(Move(time + 0.01, mention.text, context.get(mention).names, cleared[0], frozenset()))
    return frames


def _per_group(shape: Shape, context: ClauseContext, frame_of: Callable[[Group], Frame]) -> list[Frame]:
    """One frame per group the clause acts on (its sources checked); refused when there is none."""
    frames: list[Frame] = []
    for group in theme(shape, context):
        check_sources(group, context)
        frames.append(frame_of(group))
    if not frames:
        raise Unplaced(shape.end, "object:item")
    return frames


def evict_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    """"remove the tomato": off its place, anywhere (goals.py asks where if nothing needs the place)."""
    return _per_group(shape, context, lambda group: Evict(time, text_of(group), items_of(group, context, ITEM)))


def keep_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    """"do not move the apple", "without touching the apple": it stays where it is."""
    main = shape.main_of()  # a keeping: the kind came from the verb
    if not shape.negated:
        raise Unplaced(main.start, EXPECT_ACTION)

    def keep(group: Group) -> Frame:
        if group.dests:
            raise InstructionError(f"'{shape.negations[-1].text} {main.text} ... {group.dests[0].mention.text}': "
                                   "the reader cannot make a goal of where something must not go; say where it "
                                   "should be", words=group.dests[0].mention.text)
        return Keep(time, text_of(group), items_of(group, context, ITEM))

    return _per_group(shape, context, keep)


def move_frames(shape: Shape, time: float, context: ClauseContext) -> list[Frame]:
    main = shape.main
    if shape.negated:
        negated = shape.main_of()  # "not" went with the verb
        raise InstructionError(f"the reader cannot follow '{shape.negations[-1].text} {negated.text}': say what should "
                               "happen instead", words=negated.text)
    frames: list[Frame] = []
    if shape.free is not None:
        place = context.get(shape.free)
        if len(place.names) != 1 or context.view.objects.get(place.names[0]) != "location":
            raise InstructionError(f"one place to leave empty ('{place.text}' names {len(place.names)} places: say "
                                   "which one)", words=place.text)
        return [Clear(time, place.text, place.names[0], shape.means is not None)]
    groups = theme(shape, context)
    if not groups:
        raise Unplaced(shape.end, "object:item" if main is not None else EXPECT_ACTION)
    for group in groups:
        items = items_of(group, context, ITEM)
        check_sources(group, context)
        markers = {marker.kind for marker in group.markers}
        where = destination(group, items, context)
        text = text_of(group)
        if HERE in markers:
            frames.append(Keep(time, text, items, where))
        elif AWAY_WORD in markers:
            if where is not None:
                raise InstructionError(f"'{text}' says both to take it away and where to put it; say one",
                                       words=text)
            frames.append(Evict(time, text, items))
        elif IN_WAY in markers:
            frames.append(Evict(time, text, items, stated=True))
        elif where is not None:
            frames.append(Move(time, text, items, where, sliced_of(group, shape, context)))
        elif main is None and sliced_of(group, shape, context):
            frames.append(Slice(time, text, items))
            context.memory.sliced = list(items)
        elif main is not None and (main.verb_of().frame == PICK or main.verb_of().causative):
            context.note(f"'{main.text} {text}' says what to take but gives no goal by itself")
        elif main is None:
            raise Unplaced(shape.end, EXPECT_ACTION if not shape.declarative else "where it should end up ('on', "
                           "'in' ... and a location) or 'sliced'")
        else:
            raise Unplaced(shape.end, EXPECT_DEST)
    return frames


def _with_tools(shape: Shape, context: ClauseContext) -> None:
    for mention in shape.withs:
        resolved = context.get(mention)
        if all(context.view.objects.get(name) == "tool" for name in resolved.names):
            context.note(f"'with {mention.text}' says how to slice; the domain always slices on the workspace with the "
                         "tool, so it adds no goal")
        else:
            raise Unplaced(mention.start - 1, EXPECT_GAP)
