"""What a skill declares besides how it moves: the declarative half of a `motion.SkillSpec`.

A `SkillDeclaration` names a domain action's parameters, how feedback phrases a failed step of it,
which (object, location) argument pairs a failure implicates for the reviser (by the half of the
action that failed, `Phase.half`), what it grasps and cuts with, its part in a two-arm skill
(`Role`) and its execution class (paper Section V-D). The reviser, the executor and the feedback
read these; the motion level adds the stage builder and the argument check (motion/skill_spec.py).

One indexing scheme: every index counts the step's arguments as the step has them, the acting
robot being 0, so `(1, 2)` in `implicated` is the step's first and second argument after the
robot, and `{1}` in `phrase` the first.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Mapping

from vilain_tamp.contract.failures import Phase

__all__ = ["ExecutionClass", "Pairs", "Role", "SkillDeclaration"]

#: (object, location) argument indices, most plausible first (the robot is argument 0).
Pairs = tuple[tuple[int, int], ...]


class ExecutionClass(StrEnum):
    """(A) a trackable motion the executor may replan, or (B) an environment-altering learned skill."""

    TRACKABLE = "A"
    SKILL = "B"


class Role(StrEnum):
    """A skill's part in a two-arm skill, which the reviser may swap between the arms."""

    HOLD = "hold"  # holds the food down (fixture)
    CUT = "cut"  # cuts it (slice)


@dataclass(frozen=True)
class SkillDeclaration:
    """Everything declarative about one domain action (see the module docstring for the indices).

    `parameters` names the arguments (the first is always the acting robot); `phrase` completes
    "<robot> failed to ..." with the arguments in braces; `implicated` lists the (object, location)
    pairs a reach failure can be blamed on, and `implicated_by_phase` overrides it for the half
    that failed (`Phase.GRASP` or `Phase.PLACE`) of an action that does both; `grasps` is the
    argument it takes into the hand (for backjumps); `cuts` the (tool, food) a tool may touch only
    during this step and `cut_on` the surface it cuts on; `role` its part in a two-arm skill;
    `places_after_grasp`: it places what it holds in one go with a grasp, so an IK-only failure of
    its place phase is unfixable by earlier choices (motion/search_rules.py)."""

    action: str
    parameters: tuple[str, ...]
    phrase: str
    execution: ExecutionClass = ExecutionClass.TRACKABLE
    implicated: Pairs = ()
    implicated_by_phase: Mapping[Phase, Pairs] = field(default_factory=dict)
    grasps: int | None = None
    cuts: tuple[int, int] | None = None
    cut_on: int | None = None
    role: Role | None = None
    places_after_grasp: bool = False

    def __post_init__(self) -> None:
        if not self.action or self.action != self.action.lower() or not self.action.replace("_", "").isalnum():
            raise ValueError(f"a skill's action must be a lower-case PDDL name, got {self.action!r}")
        if not self.parameters or self.parameters[0] != "robot":
            raise ValueError(f"skill {self.action!r}: the first parameter must be the acting robot, got {self.parameters}")
        object.__setattr__(self, "parameters", tuple(self.parameters))
        object.__setattr__(self, "execution", ExecutionClass(self.execution))
        if self.role is not None:
            try:
                object.__setattr__(self, "role", Role(self.role))
            except ValueError:
                raise ValueError(f"skill {self.action!r}: role must be 'hold', 'cut' or None, got {self.role!r}") from None
        halves = {}
        for key, pairs in dict(self.implicated_by_phase).items():
            phase = Phase(key)
            if phase not in (Phase.GRASP, Phase.PLACE):
                raise ValueError(f"skill {self.action!r}: implicated_by_phase is keyed by 'grasp' or 'place', got {key!r}")
            halves[phase] = tuple(tuple(pair) for pair in pairs)
        object.__setattr__(self, "implicated_by_phase", halves)
        object.__setattr__(self, "implicated", tuple(tuple(pair) for pair in self.implicated))
        arguments = range(1, len(self.parameters))
        for pairs in (self.implicated, *self.implicated_by_phase.values()):
            for index in (i for pair in pairs for i in pair):
                if index not in arguments:
                    raise ValueError(f"skill {self.action!r}: implicated index {index} is not one of its arguments "
                                     f"1..{len(arguments)} after the robot")
        for name, named in (("grasps", self.grasps), ("cut_on", self.cut_on), *(("cuts", i) for i in self.cuts or ())):
            if named is not None and named not in arguments:
                raise ValueError(f"skill {self.action!r}: {name} index {named} is not one of its arguments 1..{len(arguments)}")

    def sentence(self, args: tuple[str, ...]) -> str | None:
        """`phrase` filled with the step's arguments, or None if the step has too few of them."""
        try:
            return self.phrase.format(*args)
        except (IndexError, KeyError):
            return None

    def implicated_in(self, phase: Phase | None) -> Pairs:
        """The pairs a reach failure in `phase` implicates: those of its half (`Phase.half`) if the
        skill declares them, else `implicated`."""
        half = phase.half if phase is not None else None
        return self.implicated_by_phase.get(half, self.implicated) if half is not None else self.implicated
