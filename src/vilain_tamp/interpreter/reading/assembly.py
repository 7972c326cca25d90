"""From the shape of a clause to frames: who plays which role, what the mentions mean, what is asked.

The verb decides the roles: slicing and serving take foods, clearing a place, moving an item and
a destination. A clause with no verb is read by what it holds: items and a place are a move ("the
apple on the plate, please"), sliced items alone a slicing ("cucumber slices, please"). The
subject is the theme of a declarative ("the carrot should go on the plate", "the apple needs
slicing"), the destination when the verb says it holds ("the bowl should hold the tomato", "the
plate is where the apple goes"). A clause without objects repeats the last ones ("... sliced and
served in the bowl"). Mentions are resolved in the order of the text, so coreference follows it.
Whatever is left over (a place a slicing cannot use, "with" an object that is not a tool, a "not"
the reader cannot follow, "if needed" on a goal) is refused, never dropped.
"""

from __future__ import annotations

from vilain_tamp.interpreter.lexicon import InstructionError
from vilain_tamp.interpreter.reading.errors import EXPECT_ACTION, EXPECT_DEST, EXPECT_GAP, Unplaced
from vilain_tamp.interpreter.reading.frames import Clear, Evict, Frame, Keep, Move, Serve, Slice
from vilain_tamp.interpreter.reading.mentions import Mention
from vilain_tamp.interpreter.reading.references import (
    ANY, FOOD, ITEM, LOCATION, Memory, Resolved, SceneView, check_role, resolve,
)
from vilain_tamp.interpreter.reading.shapes import Group, Place, Shape, shape_of
from vilain_tamp.interpreter.reading.units import AWAY_WORD, COND, HERE, IN_WAY, RESULT, SOURCE, Unit
from vilain_tamp.interpreter.reading.words import (
    CLEAR, EVICT, GERUND, HOLD, KEEP, KEEPING_LEMMAS, MOVE, PARTICIPLE, PICK, SERVE, SLICE,
)

__all__ = ["read_clause"]

_NOT_FOLLOWED = "something the reader can follow after 'not' ('do not move the apple', 'without touching it')"


class _Context:
    """The scene, what was said before, and where the clause's notes go."""

    def __init__(self, view: SceneView, memory: Memory, notes: list[str]) -> None:
        self.view, self.memory, self.notes = view, memory, notes
        self.resolved: dict[int, Resolved] = {}  # by mention start

    def note(self, text: str) -> None:
        if text not in self.notes:
            self.notes.append(text)

    def get(self, mention: Mention) -> Resolved:
        return self.resolved[mention.start]


def read_clause(units: list[Unit], time: float, end: int, view: SceneView, memory: Memory,
                notes: list[str], sub: bool = False) -> list[Frame]:
    """The frames of one clause (`end`: the token after it), resolving its mentions as it goes.

    A subordinate clause (`sub`: "once the apple is sliced") states what will be, so it is read as
    a request; a main clause that only states how things are is checked against the scene."""
    shape = shape_of(units, end)
    context = _Context(view, memory, notes)
    kind = "statement" if shape.statement and not sub else _kind(shape, view)
    _resolve_all(shape, kind, context)
    frames = _BUILDERS[kind](shape, time, context)
    _check_leftovers(shape, frames, context)
    if shape.means is not None:
        frames += read_clause(shape.means, time - 0.25, end, view, memory, notes)
    return frames


# -- roles and resolution -----------------------------------------------------------------------
def _kind(shape: Shape, view: SceneView) -> str:
    if shape.exist:
        return "exist"
    if shape.cleft:
        return "hold"
    main = shape.main
    if main is None:
        return "bare"
    if main.verb.frame == HOLD or (main.verb.causative and any(
            mention.names_locations(view.objects) for group in shape.subject for mention in group.items)):
        return HOLD
    if main.verb.frame == KEEP or (shape.negated and main.verb.lemma in KEEPING_LEMMAS):
        return KEEP
    return main.verb.frame


def _item_role(kind: str, subject: bool) -> str:
    if kind == "statement":
        return ANY
    if kind == HOLD and subject:
        return LOCATION
    if kind in (SLICE, SERVE):
        return FOOD
    if kind == CLEAR:
        return ANY
    return ITEM


def _resolve_all(shape: Shape, kind: str, context: _Context) -> None:
    """Resolve every mention of the clause in the order of the text, keeping `Memory` current."""
    jobs: list[tuple[Mention, str, Group | None]] = []
    for subject, groups in ((True, shape.subject), (False, shape.groups)):
        for group in groups:
            jobs += [(mention, LOCATION if mention is shape.free else _item_role(kind, subject), group)
                     for mention in group.items]
            jobs += [(place.mention, LOCATION, group) for place in group.places]
    jobs += [(place.mention, LOCATION, None) for place in shape.negated_places]
    jobs += [(mention, ANY, None) for mention in shape.withs]
    jobs += [(mention, ITEM, None) for mention in shape.beneficiaries]
    memory = context.memory
    current: Group | None = None
    for mention, role, group in sorted(jobs, key=lambda job: job[0].start):
        is_item = group is not None and mention in group.items
        if role == LOCATION and group is not None:
            memory.clause_items = [name for item in group.items if item.start in context.resolved
                                   for name in context.resolved[item.start].names]
        resolved = resolve(mention, role, context.view, memory)
        memory.clause_items = []
        context.resolved[mention.start] = resolved
        memory.mention(resolved.names)
        for note in resolved.notes:
            context.note(note)
        locations = [name for name in resolved.names if context.view.objects.get(name) == "location"]
        if locations:
            if len(locations) == 1:
                memory.place = locations[0]
        elif is_item:
            names = list(resolved.names) if group is not current else memory.items + [
                name for name in resolved.names if name not in memory.items]
            memory.items, current = names, group


def _names(mentions: list[Mention], context: _Context) -> tuple[str, ...]:
    names: list[str] = []
    for mention in mentions:
        names += [name for name in context.get(mention).names if name not in names]
    return tuple(names)


def _sliced(group: Group, shape: Shape, context: _Context) -> frozenset[str]:
    """The items of a group meant as their slices ("the cucumber slices", "apple and banana slices")."""
    if shape.secondary_sliced:
        return frozenset(_names(group.items, context))
    marked = {name for mention in group.items if context.get(mention).sliced for name in context.get(mention).names}
    last = group.items[-1] if group.items else None
    if last is not None and last.sliced and last.head is not None and all(not m.det.any for m in group.items):
        marked |= set(_names(group.items, context))  # "apple and banana slices": the slices of both
    return frozenset(marked)


def _one_place(place: Place, context: _Context) -> str:
    names = context.get(place.mention).names
    if len(names) != 1:
        raise InstructionError(f"'{place.mention.text}' names {len(names)} locations; say which one to use",
                               words=place.mention.text)
    return names[0]


def _check_sources(group: Group, context: _Context) -> None:
    """"from the tray", "that is on the tray": where the items are now; a disagreement is noted."""
    items = _names(group.items, context)
    for place in group.places:
        if place.kind != SOURCE:
            continue
        where = _one_place(place, context)
        for name in items:
            now = context.view.locations_of_items.get(name)
            if now is not None and now != where:
                context.note(f"the instruction says {name} is at {place.mention.text}, but the scene has it at {now}")


def _destination(group: Group, items: tuple[str, ...], context: _Context) -> str | None:
    """The group's destination: its last place to go; an earlier "on the tray" where the items
    already stand says where they are ("move the apple on the tray to the plate")."""
    dests = group.dests
    if not dests:
        return None
    *earlier, last = dests
    for place in earlier:
        where = _one_place(place, context)
        if not items or any(context.view.locations_of_items.get(name) != where for name in items):
            raise InstructionError(f"'{place.mention.text}' and '{last.mention.text}' give two places for "
                                   f"{', '.join(items) or 'it'}; say where it should go", words=place.mention.text)
        context.note(f"'{place.prep} {place.mention.text}' says where {', '.join(items)} stands now")
    return _one_place(last, context)


def _theme(shape: Shape, context: _Context) -> list[Group]:
    """The groups whose items the clause acts on: the subject's for a verb whose subject is what
    moves ("the carrot goes on the plate and the cucumber in the bowl", "the apple must be placed
    ..."), else the objects after the verb, else the subject, else the items last mentioned
    (ellipsis: "... sliced and served in the bowl"). Places said apart ("on the plate, put the
    apple") join the one group that has none."""
    main = shape.main
    subject_theme = main is None or main.verb.intransitive or main.verb.form == PARTICIPLE or (
        main.verb.form == GERUND and shape.declarative)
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
    return [_Elided(elided, tuple(memory.items))]


class _Elided(Group):
    """A group whose items were not said again: they are the ones last mentioned."""

    def __init__(self, group: Group, names: tuple[str, ...]) -> None:
        super().__init__([], group.places, group.markers)
        self.names = names


def _items(group: Group, context: _Context, role: str) -> tuple[str, ...]:
    if isinstance(group, _Elided):
        for name in group.names:
            check_role(context.view, name, role, name)
        return group.names
    return _names(group.items, context)


# -- frames by kind -----------------------------------------------------------------------------
def _exist(shape: Shape, time: float, context: _Context) -> list[Frame]:
    """"there is a tomato on the plate": a statement about the scene, checked; no goal."""
    frames: list[Frame] = []
    for group in shape.groups:
        items = _names(group.items, context)
        for place in group.dests:
            where = _one_place(place, context)
            for name in items:
                now = context.view.locations_of_items.get(name)
                if now != where:
                    context.note(f"the instruction says there is {name} at {where}, but the scene has it at {now}")
            context.memory.place = where
        if any(marker.kind == IN_WAY for marker in group.markers):
            frames.append(Evict(time, _text(group), items, stated=True))
        context.memory.items = list(items)
    return frames


def _statement(shape: Shape, time: float, context: _Context) -> list[Frame]:
    """"the tomato is on the plate", "the plate holds the tomato": checked against the scene; a
    statement the scene contradicts is refused (it may be a request said as a fact)."""
    pairs: list[tuple[str, str, str]] = []
    located = [mention for group in shape.subject for mention in group.items
               if mention.names_locations(context.view.objects)]
    for group in shape.all_groups():
        items = [name for name in _names(group.items, context) if context.view.objects.get(name) != "location"]
        places = [_one_place(place, context) for place in group.dests]
        if located and not places:
            places = [context.get(located[0]).names[0]]
        pairs += [(name, where, _text(group)) for name in items for where in places]
    if shape.main is not None and shape.main.verb.frame == SLICE or not pairs and shape.free is None:
        raise InstructionError(f"'{shape.main.text if shape.main else _text(shape.all_groups()[0])}': the reader takes "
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


def _hold(shape: Shape, time: float, context: _Context) -> list[Frame]:
    """"the bowl should hold the carrot", "the plate is where the apple goes": the subject is the place."""
    places = [mention for group in shape.subject for mention in group.items]
    if len(places) != 1:
        raise InstructionError("say which one place should hold it", words=shape.main.text if shape.main else None)
    (mention,) = places
    where = _one_place(Place("dest", mention, ""), context)
    frames: list[Frame] = []
    for group in shape.groups:
        if not group.items:
            continue
        if group.dests:
            raise InstructionError(f"'{_text(group)}' gives a second place besides {where}", words=_text(group))
        items = _names(group.items, context)
        frames.append(Move(time, _text(group), items, where, _sliced(group, shape, context)))
    if not frames:
        raise Unplaced(shape.end, "what it should hold (an item of the scene)")
    return frames


def _slice(shape: Shape, time: float, context: _Context) -> list[Frame]:
    groups = _theme(shape, context)
    if not groups:
        raise Unplaced(shape.end, "object:food")
    frames: list[Frame] = []
    end_state = shape.main.verb.form == PARTICIPLE  # "should end up sliced on the plate", not "slice it on ..."
    later = [verb for verb in shape.verbs[1:]]
    for group in groups:
        foods = _items(group, context, FOOD)
        _check_sources(group, context)
        frames.append(Slice(time, _text(group) or shape.main.text, foods))
        for place in group.dests:
            where = _one_place(place, context)
            if later:
                continue
            if where in context.view.workspaces and not end_state:
                context.note(f"'{place.prep} {place.mention.text}' says how to slice; the domain always slices on the "
                             "workspace with the tool, so it adds no goal")
            elif end_state:
                frames.append(Serve(time + 0.01, place.mention.text, foods, where))
            else:
                raise InstructionError(
                    f"'{shape.main.text} ... {place.prep} {place.mention.text}': slicing is done on the cutting board; to "
                    f"put the slices {place.prep} the {where}, say e.g. 'slice the {foods[0]} and serve it {place.prep} "
                    f"the {where}'", words=place.mention.text)
        for verb in later:
            where = _destination(group, foods, context)
            if where is None:
                raise Unplaced(shape.end, EXPECT_DEST)
            frames.append(Serve(time + 0.01, verb.text, foods, where) if verb.verb.frame == SERVE
                          else Move(time + 0.01, verb.text, foods, where, frozenset(foods)))
    _with_tools(shape, context)
    context.memory.sliced = [name for frame in frames if isinstance(frame, Slice) for name in frame.foods]
    return frames


def _serve(shape: Shape, time: float, context: _Context) -> list[Frame]:
    frames: list[Frame] = []
    for group in _theme(shape, context) or [Group()]:
        foods = _items(group, context, FOOD)
        if not foods:
            raise Unplaced(shape.end, "object:food")
        _check_sources(group, context)
        where = _destination(group, foods, context)
        if where is None:
            raise Unplaced(shape.end, EXPECT_DEST)
        frames.append(Serve(time, _text(group), foods, where))
    return frames


def _clear(shape: Shape, time: float, context: _Context) -> list[Frame]:
    """"clear the plate", "make room in the bowl", "clear the tomato off the plate"."""
    frames: list[Frame] = []
    for group in shape.groups:
        names = _names(group.items, context)
        places = [name for name in names if context.view.objects.get(name) == "location"]
        items = tuple(name for name in names if name not in places)
        if not group.items:  # "make room on the plate"
            frames += [Clear(time, place.mention.text, _one_place(place, context), shape.means is not None)
                       for place in group.dests]
        _check_sources(group, context)
        frames += [Clear(time, _text(group), place, shape.means is not None) for place in places]
        if items:
            frames.append(Evict(time, _text(group), items))
    if not frames:
        raise Unplaced(shape.end, "a place to clear (e.g. 'clear the plate', 'make room on the plate')")
    cleared = [frame.place for frame in frames if isinstance(frame, Clear)]
    for mention in shape.beneficiaries:  # "make room on the plate for the apple": the apple goes there
        if len(cleared) != 1:
            raise InstructionError(f"'for {mention.text}': say which one place it should go to", words=mention.text)
        frames.append(Move(time + 0.01, mention.text, context.get(mention).names, cleared[0], frozenset()))
    return frames


def _evict(shape: Shape, time: float, context: _Context) -> list[Frame]:
    frames: list[Frame] = []
    for group in _theme(shape, context):
        _check_sources(group, context)
        frames.append(Evict(time, _text(group), _items(group, context, ITEM)))
    if not frames:
        raise Unplaced(shape.end, "object:item")
    return frames


def _keep(shape: Shape, time: float, context: _Context) -> list[Frame]:
    """"do not move the apple", "without touching the apple": it stays where it is."""
    if not shape.negated:
        raise Unplaced(shape.main.start, EXPECT_ACTION)
    frames: list[Frame] = []
    for group in _theme(shape, context):
        if group.dests:
            raise InstructionError(f"'{shape.negations[-1].text} {shape.main.text} ... {group.dests[0].mention.text}': "
                                   "the reader cannot make a goal of where something must not go; say where it "
                                   "should be", words=group.dests[0].mention.text)
        _check_sources(group, context)
        frames.append(Keep(time, _text(group), _items(group, context, ITEM)))
    if not frames:
        raise Unplaced(shape.end, "object:item")
    return frames


def _move(shape: Shape, time: float, context: _Context) -> list[Frame]:
    main = shape.main
    if shape.negated:
        raise InstructionError(f"the reader cannot follow '{shape.negations[-1].text} {main.text}': say what should "
                               "happen instead", words=main.text)
    frames: list[Frame] = []
    if shape.free is not None:
        place = context.get(shape.free)
        if len(place.names) != 1 or context.view.objects.get(place.names[0]) != "location":
            raise InstructionError(f"one place to leave empty ('{place.text}' names {len(place.names)} places: say "
                                   "which one)", words=place.text)
        return [Clear(time, place.text, place.names[0], shape.means is not None)]
    groups = _theme(shape, context)
    if not groups:
        raise Unplaced(shape.end, "object:item" if main is not None else EXPECT_ACTION)
    for group in groups:
        items = _items(group, context, ITEM)
        _check_sources(group, context)
        markers = {marker.kind for marker in group.markers}
        where = _destination(group, items, context)
        text = _text(group)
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
            frames.append(Move(time, text, items, where, _sliced(group, shape, context)))
        elif main is None and _sliced(group, shape, context):
            frames.append(Slice(time, text, items))
            context.memory.sliced = list(items)
        elif main is not None and (main.verb.frame == PICK or main.verb.causative):
            context.note(f"'{main.text} {text}' says what to take but gives no goal by itself")
        elif main is None:
            raise Unplaced(shape.end, EXPECT_ACTION if not shape.declarative else "where it should end up ('on', "
                           "'in' ... and a location) or 'sliced'")
        else:
            raise Unplaced(shape.end, EXPECT_DEST)
    return frames


def _with_tools(shape: Shape, context: _Context) -> None:
    for mention in shape.withs:
        resolved = context.get(mention)
        if all(context.view.objects.get(name) == "tool" for name in resolved.names):
            context.note(f"'with {mention.text}' says how to slice; the domain always slices on the workspace with the "
                         "tool, so it adds no goal")
        else:
            raise Unplaced(mention.start - 1, EXPECT_GAP)


def _check_leftovers(shape: Shape, frames: list[Frame], context: _Context) -> None:
    """Refuse what the frames did not use: "not", "if needed", "into slices", "with ..."."""
    if shape.negations and not shape.negated and not shape.negated_places:
        raise Unplaced(shape.negations[0].start, _NOT_FOLLOWED)
    for place in shape.negated_places:
        where = _one_place(place, context)
        if any(getattr(frame, "place", None) == where for frame in frames):
            raise InstructionError(f"'not {place.prep} {place.mention.text}' contradicts the rest of the instruction",
                                   words=place.mention.text)
        context.note(f"'not {place.prep} {place.mention.text}': the goal does not put it there")
    kinds = shape.kinds()
    if COND in kinds and not all(isinstance(frame, (Clear, Evict)) for frame in frames):
        marker = next(marker for marker in shape.markers if marker.kind == COND)
        raise Unplaced(marker.start, "a goal without a condition: the reader cannot make a goal depend on 'if ...'")
    if RESULT in kinds and not any(isinstance(frame, (Slice, Serve)) or (isinstance(frame, Move) and frame.sliced)
                                   for frame in frames):
        marker = next(marker for marker in shape.markers if marker.kind == RESULT)
        raise Unplaced(marker.start, EXPECT_GAP)
    if shape.withs and (shape.main is None or shape.main.verb.frame != SLICE):
        raise Unplaced(shape.withs[0].start - 1, EXPECT_GAP)
    if shape.beneficiaries and (shape.main is None or shape.main.verb.frame != CLEAR):
        raise Unplaced(shape.beneficiaries[0].start - 1, EXPECT_GAP)


def _text(group: Group) -> str:
    return " and ".join(mention.text for mention in group.items)


_BUILDERS = {"statement": _statement, "exist": _exist, HOLD: _hold, SLICE: _slice, SERVE: _serve, CLEAR: _clear, EVICT: _evict, KEEP: _keep,
             MOVE: _move, PICK: _move, "bare": _move}
