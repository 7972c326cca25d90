"""PDDL problems (O, I, G) as values: objects, initial facts, goal literals.

The interpreter writes problems, the planner reads them, the motion layer adds facts it learnt
(`CanNotReach ...`) and the reviser edits them; a `Problem` is an immutable value so that each of
those steps produces a new problem and the history stays intact. The reader (`reader`),
the writer (`writer`) and the validator all import it from here, below all of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, Iterable, Mapping

from vilain_tamp.symbolic.logic import Atom, Literal, sorted_atoms

if TYPE_CHECKING:
    from vilain_tamp.symbolic.domain_value import Domain


@dataclass(frozen=True)
class Problem:
    """A planning problem; `objects` maps names to types in declaration order."""

    name: str
    domain_name: str
    objects: Mapping[str, str]
    init: frozenset[Atom]
    goal: tuple[Literal, ...]
    requirements: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "objects", dict(self.objects))
        object.__setattr__(self, "init", frozenset(self.init))
        object.__setattr__(self, "goal", tuple(self.goal))
        object.__setattr__(self, "requirements", tuple(self.requirements))

    def __hash__(self) -> int:
        return hash((self.name, self.domain_name, tuple(self.objects.items()), self.init, self.goal))

    @cached_property
    def _object_index(self) -> dict[str, str]:
        index: dict[str, str] = {}
        for declared in self.objects:
            index.setdefault(declared.lower(), declared)
        return index

    def object_name(self, name: str) -> str | None:
        """The declared spelling of an object, looked up case-insensitively."""
        return self._object_index.get(name.lower())

    def objects_of_type(self, domain: "Domain", type_name: str) -> list[str]:
        """Declared objects that may fill a parameter of `type_name`, in declaration order."""
        return [name for name, kind in self.objects.items() if domain.is_subtype(kind, type_name)]

    def with_init_added(self, atoms: Iterable[Atom]) -> "Problem":
        """A copy with more initial facts (e.g. a `CanNotReach` learnt from motion feedback)."""
        return self._replace(init=self.init | frozenset(atoms))

    def with_init_removed(self, atoms: Iterable[Atom]) -> "Problem":
        return self._replace(init=self.init - frozenset(atoms))

    def with_objects(self, objects: Mapping[str, str]) -> "Problem":
        """A copy with objects added (or retyped), keeping the original order first."""
        merged = dict(self.objects)
        merged.update(objects)
        return self._replace(objects=merged)

    def with_goal(self, goal: Iterable[Literal]) -> "Problem":
        return self._replace(goal=tuple(goal))

    def with_name(self, name: str) -> "Problem":
        return self._replace(name=name)

    def _replace(self, **changes: Any) -> "Problem":
        values: dict[str, Any] = {
            "name": self.name,
            "domain_name": self.domain_name,
            "objects": self.objects,
            "init": self.init,
            "goal": self.goal,
            "requirements": self.requirements,
        }
        values.update(changes)
        return Problem(**values)

    def to_dict(self) -> dict[str, Any]:
        """JSON form for records; facts as PDDL strings in the order `write_problem` uses."""
        return {
            "name": self.name,
            "domain": self.domain_name,
            "objects": dict(self.objects),
            "init": [str(atom) for atom in sorted_atoms(self.init)],
            "goal": [str(literal) for literal in self.goal],
        }
