"""A task as a person wants it: frames over the scene's objects, and the goal they mean.

The goal is computed here from the frames, not by the reader, so the corpus can tell a reading
right or wrong: a move is `At`, slicing `isSliced`, serving `isSliced` and `Served`, keeping an
item `At` where it stands now. `Task.of_goal` turns a benchmark's or generator's goal back into
frames, so its instructions can be phrased from it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from vilain_tamp.interpreter.rules.phrasing.setting import Setting

__all__ = ["Task"]


@dataclass(frozen=True)
class Task:
    """Moves (item, place), slicings, servings (food, place), items kept where they are, one arm."""

    moves: tuple[tuple[str, str], ...] = ()
    slices: tuple[str, ...] = ()
    serves: tuple[tuple[str, str], ...] = ()
    keeps: tuple[str, ...] = ()
    one_arm: bool = False

    @property
    def kind(self) -> str:
        """"move", "slice", "serve", "serve2" (two foods, two places), "together" (one place), or "mixed"."""
        if self.moves and not (self.slices or self.serves) and len(self.moves) == 1:
            return "move"
        if self.slices and not (self.moves or self.serves) and len(self.slices) == 1:
            return "slice"
        if self.serves and not (self.moves or self.slices):
            if len(self.serves) == 1:
                return "serve"
            return "together" if len({place for _, place in self.serves}) == 1 else "serve2"
        return "mixed"

    def goal(self, setting: Setting) -> tuple[str, ...]:
        """The goal literals the task means, sorted (as PDDL text)."""
        literals = {f"(At {item} {place})" for item, place in self.moves}
        literals |= {f"(isSliced {food})" for food in self.slices}
        for food, place in self.serves:
            literals |= {f"(isSliced {food})", f"(Served {food} {place})"}
        literals |= {f"(At {item} {setting.locations_of_items[item]})" for item in self.keeps}
        return tuple(sorted(literals))

    @staticmethod
    def of_goal(literals: Iterable[str]) -> "Task":
        """The frames of a goal written as PDDL literals ("(At apple plate)", ...)."""
        moves, sliced, served = [], [], []
        for literal in literals:
            name, *args = literal.strip().strip("()").split()
            if name == "At":
                moves.append((args[0], args[1]))
            elif name == "isSliced":
                sliced.append(args[0])
            elif name == "Served":
                served.append((args[0], args[1]))
        foods_served = {food for food, _ in served}
        return Task(tuple(moves), tuple(food for food in sliced if food not in foods_served), tuple(served))

    def with_keep(self, item: str) -> "Task":
        return Task(self.moves, self.slices, self.serves, self.keeps + (item,), self.one_arm)

    def with_one_arm(self) -> "Task":
        return Task(self.moves, self.slices, self.serves, self.keeps, True)
