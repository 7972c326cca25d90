"""Geometry-consistent grounding: an action's symbolic arguments checked against the world state.

Before any motion is planned for a step, what the step says about the world must be true in the
planning scene: `pick R X L` needs X standing on L, free in no other hand; `place R X L` needs R
holding X; a slice needs the knife in the slicing arm's hand and the food held down on the
workspace by the other arm. A plan from a wrong problem (a revised `At` fact that contradicts
the scene) or from the VLM-as-a-planner baseline would otherwise be "verified" by motions that
ignore its arguments. A mismatch is a `state_mismatch` failure whose message says what the world
actually holds, so the interpreter can correct its problem from it. Each skill declares its own
check (`SkillSpec.check_arguments`), written with the checks here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator

from vilain_tamp.contract.failures import Phase
from vilain_tamp.contract.measures import StateMismatch
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.core import InterfaceState, Outcome, SearchContext, Stage
from vilain_tamp.world.state import WorldState

__all__ = ["CheckArguments", "Mismatch", "first_of", "fixtured_by_other", "free_on", "hand_empty", "holds", "where"]


@dataclass(frozen=True)
class Mismatch:
    """One argument of a step that the world contradicts."""

    obj: str
    expected: str  # what the step assumes, e.g. "on tray", "held by b_bot"
    actual: str  # what the world holds, e.g. "on cutting_board"
    sentence: str  # the whole contradiction in words
    # the same as data, for whoever corrects the problem (text is never parsed back)
    expected_on: str | None = None  # the location the step assumes the object stands on
    actual_on: str | None = None  # where it stands (None when held or absent)
    holder: str | None = None  # the arm that holds or fixtures it
    hold: str | None = None  # "held" or "fixtured"
    present: bool = True

    def record(self, obj: str | None = None) -> StateMismatch:
        """The contradiction as the failure records it; `obj` names the object as the problem
        does (a food's slices are the food), by default as the check found it."""
        return StateMismatch(obj or self.obj, self.expected, self.actual, self.expected_on, self.actual_on,
                             self.holder, self.hold, self.present)


def where(state: WorldState, name: str) -> str:
    """Where an object is, in words: 'on tray', 'held by a_bot', 'not in the scene'."""
    if not state.is_present(name):
        return "not in the scene"
    robot = state.attached_to(name)
    if robot is not None:
        return f"held by {robot}"
    support = state.support_of(name)
    place = f"on {support}" if support else "standing nowhere known"
    holder = state.fixtured_by(name)
    return place + (f", fixtured by {holder}" if holder else "")


def free_on(state: WorldState, obj: str, loc: str, robot: str) -> Mismatch | None:
    """`obj` stands on `loc` and no other arm holds or fixtures it."""
    if obj not in state.model.objects:  # a location, fixture or robot named where an object belongs
        return Mismatch(obj, f"an object on {loc}", "not a movable object",
                        f"the {obj} is not a movable object (foods and tools are)", expected_on=loc)
    if not state.is_present(obj):
        return Mismatch(obj, f"on {loc}", "not in the scene", f"the {obj} is not in the scene", expected_on=loc,
                        present=False)
    holder = state.attached_to(obj)
    if holder is not None:
        who = "itself" if holder == robot else holder
        return Mismatch(obj, f"on {loc}", f"held by {holder}", f"the {obj} is held by {who}, not standing on {loc}",
                        expected_on=loc, holder=holder, hold="held")
    fixer = state.fixtured_by(obj)
    support = state.support_of(obj)
    if fixer is not None and fixer != robot:
        return Mismatch(obj, f"free on {loc}", f"fixtured by {fixer}",
                        f"the {obj} is held down by {fixer}; {robot} cannot take it from the other arm",
                        expected_on=loc, actual_on=support, holder=fixer, hold="fixtured")
    if support != loc:
        return Mismatch(obj, f"on {loc}", f"on {support}", f"the {obj} is on {support}, not on {loc}",
                        expected_on=loc, actual_on=support, holder=fixer, hold="fixtured" if fixer else None)
    return None


def hand_empty(state: WorldState, robot: str) -> Mismatch | None:
    """`robot` holds nothing and fixtures nothing."""
    busy = state.hand_busy(robot)
    if busy:
        return Mismatch(robot, "hand empty", f"holding {', '.join(busy)}",
                        f"{robot}'s gripper is not empty: it holds {' and '.join(busy)}")
    return None


def holds(state: WorldState, robot: str, obj: str) -> Mismatch | None:
    """`robot` has `obj` in its hand."""
    holder = state.attached_to(obj)
    if holder == robot:
        return None
    actual = where(state, obj)
    return Mismatch(obj, f"held by {robot}", actual, f"{robot} does not hold the {obj}: the {obj} is {actual}")


def fixtured_by_other(state: WorldState, robot: str, food: str, ws: str) -> Mismatch | None:
    """`food` lies on `ws` held down by the arm that is not `robot`."""
    wrong = free_on(state, food, ws, state.fixtured_by(food) or robot)
    if wrong is not None:
        return wrong
    fixer = state.fixtured_by(food)
    if fixer is None:
        return Mismatch(food, f"fixtured on {ws}", f"on {ws}, not fixtured",
                        f"the {food} lies on {ws} but no arm holds it down")
    if fixer == robot:
        return Mismatch(food, "fixtured by the other arm", f"fixtured by {robot}",
                        f"{robot} itself holds the {food} down and cannot also slice it")
    return None


def first_of(*checks: Callable[[], Mismatch | None]) -> Mismatch | None:
    """The first mismatch the checks find, in order (later checks are not run)."""
    for check in checks:
        found = check()
        if found is not None:
            return found
    return None


class CheckArguments(Stage):
    """First stage of every action: the step's arguments must agree with the planning scene."""

    type_name = "CheckArguments"
    phase = Phase.CHECK

    def __init__(self, step: StepRef, check: Callable[[StepRef, WorldState], Mismatch | None] | None = None) -> None:
        super().__init__("check arguments")
        self.step = step
        self.check = check  # the skill's argument check (SkillSpec.check_arguments); None checks nothing

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        mismatch = self.check(self.step, state.world) if self.check is not None else None
        if mismatch is not None:
            obj = state.world.model.item_of(mismatch.obj)  # a food's slices are the food in the problem
            self.fail("state_mismatch", f"the step '{self.step.text()}' contradicts the world: {mismatch.sentence}",
                      robot=self.step.args[0] if self.step.args else None, objects=(obj,),
                      mismatch=mismatch.record(obj))
            return
        yield Outcome(state)
