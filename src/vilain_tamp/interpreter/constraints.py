"""Robot constraints of an instruction: which arms the task may use.

"with one arm only", "using one arm", "only b_bot", "use b_bot to ...", "without the left arm",
"with the right arm", "b_bot only". A constraint restricts the robots of the problem the rules
interpreter writes, exactly as a task's `Observation.robots` restriction does (the excluded
robots, and their HandEmpty facts, are left out of the problem).

Sides: the camera looks at the kitchen from the front (+x side), and a_bot appears on the LEFT of
the image and b_bot on the RIGHT (`vilain_tamp.world.model`, CAMERA_*: "a_bot on the left, b_bot
on the right"), so "the left arm" is a_bot and "the right arm" is b_bot.

"one arm" without saying which: the first robot of the problem in scene order (a_bot in the
benchmark scenes). The rules interpreter does not know which arm reaches what (it learns that
from motion feedback), so it does not choose by reachability; the choice is recorded in a note.
When the task already allows one arm, "one arm" keeps it.

Grammar (between or around the actions, like the other words that carry no goal)::

    arm  := [lead] {quantifier} (arm-word | robot) ["only" | "alone"] ["to"]
    lead := "using" | "with" | "by" | "use" | "without" | "not using" | "only" ...
"""

from __future__ import annotations

from dataclasses import dataclass

from vilain_tamp.interpreter.lexicon import ARM_QUANTIFIERS, ARM_WORDS, InstructionError

__all__ = ["ArmConstraint", "SIDE_ROBOTS", "apply_arm_constraints"]

# The robot each side names (see the module docstring for the camera convention).
SIDE_ROBOTS = {"left": "a_bot", "right": "b_bot"}
_NEGATIVE_LEADS: tuple[tuple[str, ...], ...] = (("not", "using"), ("not", "with"), ("without",))
_LEADS: tuple[tuple[str, ...], ...] = _NEGATIVE_LEADS + (
    ("only", "using"), ("only", "use"), ("only", "with"), ("using",), ("with",), ("by",), ("use",), ("only",),
)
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


class _ArmPhrases:
    """Parser mixin: reads an arm phrase in a gap and records it (`self.constraints`)."""

    def arm_adjunct(self) -> bool:
        save = self.pos
        lead = self.accept_any(_LEADS)
        words: list[str] = []
        while self.peek() in ARM_QUANTIFIERS or self.peek() == "single":
            words.append(self.peek())
            self.pos += 1
        head = self.peek()
        if head not in ARM_WORDS and head not in self.lexicon.robots:
            self.pos = save
            return False
        if lead is None and head not in self.lexicon.robots:
            self.pos = save  # a bare "the arm" is not a constraint; "b_bot only" is
            return False
        self.pos += 1
        trailing_only = self.accept("only") or self.accept("alone")
        if lead is None and not trailing_only:
            self.pos = save
            return False
        if lead in (("use",), ("only", "use")):
            self.accept("to")
        text = self.text(save, self.pos)
        named = [head] if head in self.lexicon.robots else [SIDE_ROBOTS[w] for w in words if w in SIDE_ROBOTS]
        one = not named and head in ARM_WORDS and bool(_SINGULAR & set(words)) and not (_ALL & (set(words) | {head}))
        constraint = ArmConstraint(text, tuple(dict.fromkeys(named)), lead in _NEGATIVE_LEADS, one and lead not in
                                   _NEGATIVE_LEADS)
        self.constraints.append(constraint)
        if not constraint.restricts:
            self.notes.append(f"'{text}' does not restrict the arms")
        return True


def _describe(constraint: ArmConstraint) -> str:
    """'a_bot (the left arm)' when the phrase said the side, else the names."""
    said = constraint.text.split()
    parts = []
    for name in constraint.named:
        side = next((side for side, robot in SIDE_ROBOTS.items() if robot == name and side in said), None)
        parts.append(f"{name} (the {side} arm)" if side else name)
    return ", ".join(parts)


def apply_arm_constraints(
    constraints: list[ArmConstraint], robots: list[str], notes: list[str]
) -> tuple[str, ...] | None:
    """The robots left by the constraints from `robots` (the problem's, in scene order); None if none restricts."""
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
            if len(allowed) > 1:
                notes.append(
                    f"'{constraint.text}' does not say which arm; chose {allowed[0]}, the first arm of the scene "
                    "(the rules interpreter does not know which arm reaches what)"
                )
            allowed = allowed[:1]
        if not allowed:
            raise InstructionError(
                f"'{constraint.text}' leaves no arm: the task allows only {', '.join(robots) or 'no arm'}",
                words=constraint.text,
            )
    return tuple(allowed)
