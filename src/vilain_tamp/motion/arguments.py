"""Geometry-consistent grounding: an action's symbolic arguments checked against the world state.

Before any motion is planned for a step, what the step says about the world must be true in the
planning scene: `pick R X L` needs X standing on L, free in no other hand; `place R X L` needs R
holding X; a slice needs the knife in the slicing arm's hand and the food held down on the
workspace by the other arm. A plan from a wrong problem (a revised `At` fact that contradicts
the scene) or from the VLM-as-a-planner baseline would otherwise be "verified" by motions that
ignore its arguments. A mismatch is a `state_mismatch` failure whose message says what the world
actually holds, so the interpreter can correct its problem from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator

from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.core import InterfaceState, Outcome, SearchContext, Stage
from vilain_tamp.world.model import slices_name
from vilain_tamp.world.state import WorldState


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

    def details(self) -> dict[str, object]:
        data: dict[str, object] = {"object": self.obj, "expected": self.expected, "actual": self.actual}
        for key in ("expected_on", "actual_on", "holder", "hold"):
            if getattr(self, key) is not None:
                data[key] = getattr(self, key)
        if not self.present:
            data["present"] = False
        return data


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


def _free_on(state: WorldState, obj: str, loc: str, robot: str) -> Mismatch | None:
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


def _hand_empty(state: WorldState, robot: str) -> Mismatch | None:
    busy = state.hand_busy(robot)
    if busy:
        return Mismatch(robot, "hand empty", f"holding {', '.join(busy)}",
                        f"{robot}'s gripper is not empty: it holds {' and '.join(busy)}")
    return None


def _holds(state: WorldState, robot: str, obj: str) -> Mismatch | None:
    holder = state.attached_to(obj)
    if holder == robot:
        return None
    actual = where(state, obj)
    return Mismatch(obj, f"held by {robot}", actual, f"{robot} does not hold the {obj}: the {obj} is {actual}")


def _fixtured_by_other(state: WorldState, robot: str, food: str, ws: str) -> Mismatch | None:
    wrong = _free_on(state, food, ws, state.fixtured_by(food) or robot)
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


def _first(*checks: Callable[[], Mismatch | None]) -> Mismatch | None:
    for check in checks:
        found = check()
        if found is not None:
            return found
    return None


def check_step(step: StepRef, state: WorldState) -> Mismatch | None:
    """The first argument of `step` the world state contradicts, or None if all agree."""
    a = step.args
    act = step.action
    if act == "pick" and len(a) == 3:
        return _first(lambda: _free_on(state, a[1], a[2], a[0]), lambda: _hand_empty(state, a[0]))
    if act == "place" and len(a) == 3:
        return _holds(state, a[0], a[1])
    if act == "equip_tool" and len(a) == 4:
        return _first(lambda: _free_on(state, a[1], a[2], a[0]), lambda: _hand_empty(state, a[0]))
    if act == "unequip_tool" and len(a) == 3:
        return _holds(state, a[0], a[1])
    if act == "fixture" and len(a) == 3:
        return _first(lambda: _free_on(state, a[1], a[2], a[0]), lambda: _hand_empty(state, a[0]))
    if act == "slice" and len(a) == 4:
        return _first(lambda: _holds(state, a[0], a[1]), lambda: _fixtured_by_other(state, a[0], a[2], a[3]))
    if act == "clean_up" and len(a) == 2:
        food = a[1]
        held = [n for n in (food, slices_name(food)) if state.fixtured_by(n) == a[0]]
        if not held:
            actual = where(state, slices_name(food) if state.is_present(slices_name(food)) else food)
            return Mismatch(food, f"fixtured by {a[0]}", actual, f"{a[0]} does not hold the {food} down: it is {actual}")
        return None
    if act == "serve_food" and len(a) == 4:
        slices = slices_name(a[1])
        if not state.is_present(slices):
            return Mismatch(a[1], "sliced", where(state, a[1]), f"the {a[1]} has not been sliced: it is {where(state, a[1])}")
        return _first(lambda: _free_on(state, slices, a[2], a[0]), lambda: _hand_empty(state, a[0]))
    return None


class CheckArguments(Stage):
    """First stage of every action: the step's arguments must agree with the planning scene."""

    type_name = "CheckArguments"

    def __init__(self, step: StepRef) -> None:
        super().__init__("check arguments")
        self.step = step

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        mismatch = check_step(self.step, state.world)
        if mismatch is not None:
            self.fail("state_mismatch", f"the step '{self.step.text()}' contradicts the world: {mismatch.sentence}",
                      robot=self.step.args[0] if self.step.args else None, objects=(mismatch.obj,),
                      details=mismatch.details())
            return
        yield Outcome(state)
