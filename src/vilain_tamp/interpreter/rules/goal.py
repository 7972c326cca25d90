"""The rules interpreter's goal estimator: an English instruction to PDDL goal literals.

The rules interpreter stands in for ViLaIn's goal estimator when no model is available, so it
must understand what a person would write in the kitchen and refuse the rest with a message a
person can act on: understood, or asked to rephrase, never misunderstood. It is a semantic
reader (`reading/`), not a sentence grammar: an instruction is read into frames (move an item to a
place, slice a food, serve it at a place, keep an item where it is, clear a place, use only some
arms) from its parts in any order: verbs and their participle and gerund forms ("placed",
"needs slicing"), bare requests ("the apple to the plate, please"), declaratives of the end state
("the apple belongs on the plate", "the bowl should hold the tomato"), places by name, category
("the fruit"), ordinal ("the second plate"), side in the camera image ("the plate on the right"),
relation ("the other plate", "the plate with the tomato"), coordination and ellipsis ("... and the
pear in the bowl"), coreference ("it", "them", "the slices", "there"), order words ("then",
"after slicing it", "before", "first") and politeness or asides it can check or ignore. Every
choice the reader makes becomes a note; a word it cannot place in a frame is an error naming it.

Arm phrases restrict the robots (`GoalParse.robots`), which the rules interpreter leaves out of
the problem like a task's robot restriction (constraints.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

from vilain_tamp.interpreter.rules.constraints import ArmChooser, apply_arm_constraints
from vilain_tamp.interpreter.rules.lexicon import *  # noqa: F401,F403  (the public vocabulary stays importable here)
from vilain_tamp.interpreter.rules.lexicon import PUNCTUATION, InstructionError, tokenize
from vilain_tamp.interpreter.rules.reading.reader import check_length, read
from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.world.camera_view import ImagePlace

__all__ = ["GoalParse", "InstructionError", "parse_goal", "tokenize"]


@dataclass(frozen=True)
class GoalParse:
    """The goal literals of an instruction, the objects it mentions (first mention first), and notes."""

    literals: tuple[Literal, ...]
    mentions: tuple[str, ...]
    notes: tuple[str, ...]
    #: the robots the instruction's arm phrases leave ("with the right arm": b_bot), in the order of
    #: the problem's objects; None when no phrase restricts the arms (constraints.py)
    robots: tuple[str, ...] | None = None


def parse_goal(
    instruction: str,
    objects: Mapping[str, str],
    knowledge: DomainKnowledge | None = None,
    scene_locations_of_items: Mapping[str, str] | None = None,
    places: Mapping[str, ImagePlace] | None = None,
    workspaces: frozenset[str] | None = None,
    choose_arm: Callable[[Sequence[str], tuple[Literal, ...]], tuple[str, str]] | None = None,
) -> GoalParse:
    """Read an instruction into goal literals over `objects` (name -> PDDL type).

    `knowledge` supplies the categories ("fruit") and descriptions used to resolve words that are
    not object names; `scene_locations_of_items` (item -> the location it stands on) resolves "the
    other plate", "an empty plate" and "leave it where it is"; `places` (object -> where it appears
    in the camera image) resolves "the plate on the right"; `workspaces` are where slicing happens;
    `choose_arm(allowed robots, goal)` picks the arm of "with one arm" and says why. Raises
    `InstructionError` for anything it cannot read.
    """
    if not isinstance(instruction, str) or not instruction.strip():
        raise InstructionError("the instruction is empty; expected e.g. 'put the apple on the plate'")
    check_length(instruction)
    if not any(token not in PUNCTUATION for token in tokenize(instruction)):
        raise InstructionError(
            f"the instruction '{instruction.strip()}' has no words; expected e.g. 'put the apple on the plate'"
        )
    reading = read(instruction, objects, knowledge, scene_locations_of_items, places, workspaces)
    if not reading.literals:
        raise InstructionError(
            f"the instruction '{instruction.strip()}' gives no goal: say where to put things ('put the apple on "
            "the plate'), what to slice ('slice the carrot') or where to serve it ('serve it in the bowl')"
        )
    notes = list(reading.notes)
    choose: ArmChooser | None = None
    if choose_arm is not None:
        choose = lambda allowed: choose_arm(allowed, reading.literals)  # noqa: E731
    robots = apply_arm_constraints(
        list(reading.constraints), [name for name, kind in objects.items() if kind == "robot"], notes, choose
    )
    return GoalParse(reading.literals, reading.mentions, tuple(notes), robots)

