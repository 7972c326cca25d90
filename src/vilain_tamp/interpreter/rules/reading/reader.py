"""The semantic reader: an instruction and a scene to goal literals, mentions, notes and arm phrases.

Words (tokens.py) are cut into units (units.py); fillers and arm phrases are taken out, asides
checked against the phrase they refine; the rest is split into clauses ordered in time
(clauses.py); each clause is read into frames (shapes.py, then assembly.py with context.py,
requests.py and statements.py) with its mentions resolved against the scene (references.py,
positions.py); the frames become the goal (goals.py). A word that cannot be placed stops the
reading with a one-line error naming it (errors.py).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

from vilain_tamp.interpreter.rules.constraints import ArmConstraint
from vilain_tamp.interpreter.rules.lexicon import InstructionError, _build_lexicon
from vilain_tamp.interpreter.rules.reading.assembly import read_clause
from vilain_tamp.interpreter.rules.reading.clauses import split
from vilain_tamp.interpreter.rules.reading.errors import Unplaced, refusal
from vilain_tamp.interpreter.rules.reading.frames import Frame
from vilain_tamp.interpreter.rules.reading.goals import goal_literals
from vilain_tamp.interpreter.rules.reading.mentions import Mention
from vilain_tamp.interpreter.rules.reading.references import Memory, SceneView, expect_object
from vilain_tamp.interpreter.rules.reading.tokens import ASIDE_OPEN, DASH, words_of
from vilain_tamp.interpreter.rules.reading.units import ARMS, ASIDE, COND, FILLER, GLUE_WORD, MENTION, STOP, Unit, chunk
from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.world.camera_view import ImagePlace

__all__ = ["MAX_WORDS", "Reading", "check_length", "read"]

#: the longest instruction read (a person's request is a few dozen words; this bounds the work)
MAX_WORDS = 300

_EXPECT_ASIDE = "a short aside the reader can check against what it refines ('(the left one)')"


@dataclass(frozen=True)
class Reading:
    """What the reader made of an instruction."""

    literals: tuple[Literal, ...]
    mentions: tuple[str, ...]
    notes: tuple[str, ...]
    constraints: tuple[ArmConstraint, ...]
    frames: tuple[Frame, ...]


def check_length(instruction: str) -> None:
    """Refuse an instruction too long to be a request before any work is spent on it."""
    count = len(instruction.split())
    if count > MAX_WORDS or len(instruction) > MAX_WORDS * 24:
        raise InstructionError(f"cannot read the instruction '{instruction.strip()}': it is {count} words long, and the "
                               f"reader takes up to {MAX_WORDS}; say it in shorter requests, one at a time")


def read(instruction: str, objects: Mapping[str, str], knowledge: DomainKnowledge | None = None,
         locations_of_items: Mapping[str, str] | None = None, places: Mapping[str, ImagePlace] | None = None,
         workspaces: frozenset[str] | None = None) -> Reading:
    """Read `instruction` against the scene: `objects` (name -> type), where items stand, the image
    places of objects (for "left"/"right") and the workspace locations. Raises InstructionError."""
    check_length(instruction)
    tokens = words_of(instruction)
    if tokens and tokens[-1].word > MAX_WORDS:
        raise InstructionError(f"cannot read the instruction '{instruction.strip()}': it is {tokens[-1].word} words "
                               f"long, and the reader takes up to {MAX_WORDS}; say it in shorter requests, one at a time")
    words = [token.text for token in tokens]
    lexicon = _build_lexicon(objects, knowledge)
    view = SceneView(objects, lexicon, dict(locations_of_items or {}), places,
                     workspaces if workspaces is not None else frozenset({"cutting_board"}) & set(objects))
    try:
        units, constraints = _prepare(chunk(words, lexicon, objects))
        clauses = split(units)
        memory = Memory()
        notes: list[str] = []
        frames: list[Frame] = []
        for index, clause in enumerate(clauses):
            end = clause.units[-1].end if index + 1 < len(clauses) else len(tokens)
            frames += read_clause(clause.units, clause.time, end, view, memory, notes, clause.sub)
    except Unplaced as stop:
        expected = stop.expected
        if expected.startswith("object:"):
            expected = expect_object(view, expected.split(":", 1)[1])
        raise refusal(instruction, tokens, stop.at, expected) from None
    ordered = any(clause.relation in ("then", "earlier") or clause.sub or clause.first for clause in clauses)
    literals = goal_literals(frames, view, ordered, notes)
    return Reading(tuple(literals), tuple(memory.mentions), tuple(notes), tuple(constraints), tuple(frames))


def _prepare(units: list[Unit]) -> tuple[list[Unit], list[ArmConstraint]]:
    """Take out fillers and arm phrases, and fold each aside into the mention it refines."""
    kept: list[Unit] = []
    constraints: list[ArmConstraint] = []
    at = 0
    while at < len(units):
        unit = units[at]
        if unit.kind == FILLER:
            at += 1
        elif unit.kind == ARMS:
            constraints.append(unit.arms_of())
            at += 1
        elif unit.kind == ASIDE:
            at = _aside(units, at, kept)
        else:
            kept.append(unit)
            at += 1
    return kept, constraints


def _aside(units: list[Unit], at: int, kept: list[Unit]) -> int:
    """An aside from `at` ("(the left one)", "-- the red one --"): politeness is dropped, one mention
    refines the mention before it; anything else is refused. Returns where reading goes on."""
    opening = units[at]
    closing = ")" if opening.value == ASIDE_OPEN else DASH
    end = at + 1
    while end < len(units) and not (units[end].kind == ASIDE and units[end].value == closing):
        end += 1
    inside = [unit for unit in units[at + 1:end] if unit.kind not in (FILLER, GLUE_WORD, STOP)]
    after = end + 1 if end < len(units) else end
    if all(unit.kind == COND for unit in inside):  # "(if needed)": read as if it stood outside
        kept.extend(inside)
        return after
    if opening.value == DASH and end >= len(units) and inside[0].kind != MENTION:
        raise Unplaced(opening.start, _EXPECT_ASIDE)
    if len(inside) == 1 and inside[0].kind == MENTION and kept and kept[-1].kind == MENTION:
        merged = _merge(kept[-1].mention_of(), inside[0].mention_of())
        if merged is not None:
            previous = kept[-1]
            kept[-1] = replace(previous, end=inside[0].end, mention=merged)
            return after
    raise Unplaced(opening.start, _EXPECT_ASIDE)


def _merge(before: Mention, aside: Mention) -> Mention | None:
    """"a plate (the left one)": one phrase saying both; None when the aside names something else."""
    if aside.pronoun not in (None, "one") or aside.of is not None:
        return None
    head = before.head
    if aside.head is not None:
        if before.head is None or not set(aside.head.names) <= set(before.head.names):
            return None
        head = aside.head
    det = aside.det if before.det.indefinite or not before.det.any else before.det
    return replace(before, head=head, det=det, sides=before.sides + aside.sides,
                   modifiers=before.modifiers + aside.modifiers, sliced=before.sliced or aside.sliced,
                   holding=aside.holding or before.holding, standing=aside.standing or before.standing,
                   text=f"{before.text} ({aside.text})")
