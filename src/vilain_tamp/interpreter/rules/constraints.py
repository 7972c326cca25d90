"""Robot constraints of an instruction: which arms the task may use.

"with one arm only", "using one arm", "only use one robot", "one-handed", "only b_bot", "use b_bot
to ...", "without the left arm", "with the right arm", "b_bot only". A constraint restricts the
robots of the problem the rules interpreter writes, exactly as a task's `Observation.robots`
restriction does (the excluded robots, and their HandEmpty facts, are left out of the problem).

Sides: the camera looks at the kitchen from the front (+x side), and a_bot appears on the LEFT of
the image and b_bot on the RIGHT (world/camera_view.py), so "the left arm" is a_bot and "the right
arm" is b_bot.

"one arm" without saying which means an arm that can do the task: the caller may pass a chooser
that picks it by the scene's reachability of the objects involved (the rules interpreter does,
arm_choice.py) and says why; without one, the first robot of the problem in scene order is taken
and the note says so. When the task already allows one arm, "one arm" keeps it.

Phrase (read anywhere around the actions, like the other words that carry no goal)::

    arm  := [lead] {quantifier} (arm-word | robot) ["only" | "alone"] ["to"] | "one-handed"
    lead := "using" | "with" | "by" | "use" | "only use" | "without" | "not using" | "only" ...
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

from vilain_tamp.interpreter.rules.lexicon import ARM_QUANTIFIERS, ARM_WORDS, InstructionError

__all__ = ["ArmChooser", "ArmConstraint", "SIDE_ROBOTS", "apply_arm_constraints", "read_arm_phrase"]

#: picks one of the allowed robots for "one arm": (robot, why) -- see arm_choice.py
ArmChooser = Callable[[Sequence[str]], tuple[str, str]]
# The robot each side names (see the module docstring for the camera convention).
SIDE_ROBOTS = {"left": "a_bot", "right": "b_bot"}
_NEGATIVE_LEADS: tuple[tuple[str, ...], ...] = (("not", "using"), ("not", "with"), ("without",))
_LEADS: tuple[tuple[str, ...], ...] = _NEGATIVE_LEADS + (
    ("only", "using"), ("only", "use"), ("only", "with"), ("just", "use"), ("just", "using"), ("just", "with"),
    ("do", "it", "with"), ("do", "this", "with"), ("using",), ("with",), ("by",), ("use",), ("only",), ("just",),
)
_HANDED = frozenset({("one", "handed"), ("single", "handed")})
_SINGULAR = frozenset({"one", "single", "a", "just"})
_ALL = frozenset({"both", "two", "arms", "hands", "grippers"})


@dataclass(frozen=True)
class ArmConstraint:
    """One arm phrase: the robots it names (by name or side), whether it excludes them, or "one arm"."""

    text: str
    named: tuple[str, ...] = ()
    exclude: bool = False
    one: bool = False  # "one arm" without naming it

    @property
    def restricts(self) -> bool:
        return bool(self.named) or self.one


def read_arm_phrase(words: list[str], at: int, robots: frozenset[str]) -> tuple[ArmConstraint, int] | None:
    """The arm phrase starting at `at` and where it ends, or None (`robots`: the robot names known)."""
    start = at
    if tuple(words[at:at + 2]) in _HANDED:  # "one-handed", "single-handed"
        return ArmConstraint(" ".join(words[at:at + 2]), one=True), at + 2
    lead = next((option for option in _LEADS if tuple(words[at:at + len(option)]) == option), None)
    if lead is not None:
        at += len(lead)
    said: list[str] = []
    while at < len(words) and words[at] in ARM_QUANTIFIERS:
        said.append(words[at])
        at += 1
    head = words[at] if at < len(words) else None
    if head is None or (head not in ARM_WORDS and head not in robots):
        return None
    if lead is None and head not in robots:
        return None  # a bare "the arm" is not a constraint; "b_bot only" is
    at += 1
    trailing = at < len(words) and words[at] in ("only", "alone")
    if trailing:
        at += 1
    if lead is None and not trailing:
        return None
    if lead is not None and lead[-1] == "use" and at < len(words) and words[at] == "to":
        at += 1
    text = " ".join(words[start:at])
    named = [head] if head in robots else [SIDE_ROBOTS[word] for word in said if word in SIDE_ROBOTS]
    negative = lead in _NEGATIVE_LEADS
    one = not named and head in ARM_WORDS and bool(_SINGULAR & set(said)) and not (_ALL & (set(said) | {head}))
    return ArmConstraint(text, tuple(dict.fromkeys(named)), negative, one and not negative), at


def _describe(constraint: ArmConstraint) -> str:
    """'a_bot (the left arm)' when the phrase said the side, else the names."""
    said = constraint.text.split()
    parts = []
    for name in constraint.named:
        side = next((side for side, robot in SIDE_ROBOTS.items() if robot == name and side in said), None)
        parts.append(f"{name} (the {side} arm)" if side else name)
    return ", ".join(parts)


def apply_arm_constraints(
    constraints: list[ArmConstraint], robots: list[str], notes: list[str], choose: ArmChooser | None = None
) -> tuple[str, ...] | None:
    """The robots left by the constraints from `robots` (the problem's, in scene order); None if none
    restricts. `choose` picks the arm of "one arm" among those still allowed."""
    if not any(constraint.restricts for constraint in constraints):
        return None
    allowed = list(robots)
    for constraint in constraints:
        sides = _describe(constraint)
        if constraint.exclude and constraint.named:
            allowed = [robot for robot in allowed if robot not in constraint.named]
            notes.append(f"'{constraint.text}': the problem leaves out {sides}")
        elif constraint.named:
            missing = [name for name in constraint.named if name not in allowed]
            if missing:
                raise InstructionError(
                    f"'{constraint.text}' asks for {sides}, but the task allows only {', '.join(robots) or 'no arm'}",
                    words=constraint.text,
                )
            allowed = [robot for robot in allowed if robot in constraint.named]
            notes.append(f"'{constraint.text}': the problem uses {sides} only")
        elif constraint.one:
            if len(allowed) > 1 and choose is not None:
                robot, why = choose(tuple(allowed))
                notes.append(f"'{constraint.text}' does not say which arm; chose {robot}: {why}")
                allowed = [robot]
            elif len(allowed) > 1:
                notes.append(f"'{constraint.text}' does not say which arm; chose {allowed[0]}, the first arm of the "
                             "scene (no reachability was given to choose by)")
                allowed = allowed[:1]
        if not allowed:
            raise InstructionError(
                f"'{constraint.text}' leaves no arm: the task allows only {', '.join(robots) or 'no arm'}",
                words=constraint.text,
            )
    return tuple(allowed)
