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

from vilain_tamp.interpreter.rules.lexicon import InstructionError
from vilain_tamp.interpreter.rules.reading.context import ClauseContext, one_place
from vilain_tamp.interpreter.rules.reading.errors import EXPECT_GAP, Unplaced
from vilain_tamp.interpreter.rules.reading.frames import Clear, Evict, Frame, Move, Serve, Slice
from vilain_tamp.interpreter.rules.reading.mentions import Mention
from vilain_tamp.interpreter.rules.reading.references import ANY, FOOD, ITEM, LOCATION, Memory, SceneView, resolve
from vilain_tamp.interpreter.rules.reading.requests import (
    clear_frames,
    evict_frames,
    hold_frames,
    keep_frames,
    move_frames,
    serve_frames,
    slice_frames,
)
from vilain_tamp.interpreter.rules.reading.shapes import Group, Shape, shape_of
from vilain_tamp.interpreter.rules.reading.statements import exist_frames, statement_frames
from vilain_tamp.interpreter.rules.reading.units import COND, RESULT, Unit
from vilain_tamp.interpreter.rules.reading.words import (
    CLEAR,
    EVICT,
    HOLD,
    KEEP,
    KEEPING_LEMMAS,
    MOVE,
    PICK,
    SERVE,
    SLICE,
)

__all__ = ["read_clause"]

_NOT_FOLLOWED = "something the reader can follow after 'not' ('do not move the apple', 'without touching it')"


def read_clause(units: list[Unit], time: float, end: int, view: SceneView, memory: Memory,
                notes: list[str], sub: bool = False) -> list[Frame]:
    """The frames of one clause (`end`: the token after it), resolving its mentions as it goes.

    A subordinate clause (`sub`: "once the apple is sliced") states what will be, so it is read as
    a request; a main clause that only states how things are is checked against the scene."""
    shape = shape_of(units, end)
    context = ClauseContext(view, memory, notes)
    kind = "statement" if shape.statement and not sub else _kind(shape, view)
    if shape.negated and kind not in (KEEP, MOVE, PICK):
        main = shape.main_of()  # "not" went with the verb
        raise InstructionError(f"the reader cannot follow '{shape.negations[-1].text} {main.text}': say what should "
                               "happen instead", words=main.text)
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
    verb = main.verb_of()
    if verb.frame == HOLD or (verb.causative and any(
            mention.names_locations(view.objects) for group in shape.subject for mention in group.items)):
        return HOLD
    if verb.frame == KEEP or (shape.negated and verb.lemma in KEEPING_LEMMAS):
        return KEEP
    return verb.frame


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


def _resolve_all(shape: Shape, kind: str, context: ClauseContext) -> None:
    """Resolve every mention of the clause in the order of the text, keeping `Memory` current."""
    jobs: list[tuple[Mention, str, Group | None]] = []
    for subject, groups in ((True, shape.subject), (False, shape.groups)):
        for listed in groups:
            jobs += [(mention, LOCATION if mention is shape.free else _item_role(kind, subject), listed)
                     for mention in listed.items]
            jobs += [(place.mention, LOCATION, listed) for place in listed.places]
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


def _check_leftovers(shape: Shape, frames: list[Frame], context: ClauseContext) -> None:
    """Refuse what the frames did not use: "not", "if needed", "into slices", "with ..."."""
    if shape.negations and not shape.negated and not shape.negated_places:
        raise Unplaced(shape.negations[0].start, _NOT_FOLLOWED)
    for place in shape.negated_places:
        where = one_place(place, context)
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
    if shape.withs and (shape.main is None or shape.main.verb_of().frame != SLICE):
        raise Unplaced(shape.withs[0].start - 1, EXPECT_GAP)
    if shape.beneficiaries and (shape.main is None or shape.main.verb_of().frame != CLEAR):
        raise Unplaced(shape.beneficiaries[0].start - 1, EXPECT_GAP)


_BUILDERS = {"statement": statement_frames, "exist": exist_frames, HOLD: hold_frames, SLICE: slice_frames,
             SERVE: serve_frames, CLEAR: clear_frames, EVICT: evict_frames, KEEP: keep_frames, MOVE: move_frames,
             PICK: move_frames, "bare": move_frames}
