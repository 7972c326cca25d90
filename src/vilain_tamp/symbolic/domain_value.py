"""The planning domain as a value: types, predicates and action schemas, with case-insensitive lookup.

Everything above the symbolic layer asks the domain questions ("is `handemtpy` a predicate?",
"what does `pick` need?", "is a `food` an `item`?"). Names come back in the domain's own
spelling (`CanNotReach`), whatever case the question used, because PDDL is case-insensitive.
Reading a domain from text is `domain_reader`; both it and `domain` import these records.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from vilain_tamp.symbolic import names
from vilain_tamp.symbolic.logic import Atom, Literal

ROOT_TYPE = "object"


@dataclass(frozen=True)
class TypedParam:
    """A parameter of a predicate or action: `?robot - robot`."""

    name: str
    type: str

    def __str__(self) -> str:
        return f"{self.name} - {self.type}"


@dataclass(frozen=True)
class ActionSchema:
    """A lifted STRIPS action: typed parameters, precondition literals, effect literals."""

    name: str
    params: tuple[TypedParam, ...]
    preconditions: tuple[Literal, ...]
    effects: tuple[Literal, ...]

    @property
    def add_effects(self) -> tuple[Atom, ...]:
        return tuple(effect.atom for effect in self.effects if effect.positive)

    @property
    def delete_effects(self) -> tuple[Atom, ...]:
        return tuple(effect.atom for effect in self.effects if not effect.positive)

    def signature(self) -> str:
        """`(pick ?robot - robot ?obj - item ?loc - location)`, for messages and prompts."""
        return "(" + " ".join([self.name, *(str(param) for param in self.params)]) + ")"

    def bind(self, args: tuple[str, ...]) -> dict[str, str]:
        """Map parameter variables to the given objects (the caller checked the arity)."""
        return {param.name: arg for param, arg in zip(self.params, args)}


@dataclass(frozen=True)
class Domain:
    """A parsed PDDL domain; read-only by convention (build a new one to change it)."""

    name: str
    requirements: tuple[str, ...]
    types: dict[str, str | None]  # type -> parent type; the root `object` maps to None
    constants: dict[str, str]  # constant -> type
    predicates: dict[str, tuple[TypedParam, ...]]
    actions: dict[str, ActionSchema]
    source: str = field(repr=False, default="")
    path: str | None = None

    def __hash__(self) -> int:  # the dict fields are not hashable; the text determines the rest
        return hash((self.name, self.source))

    # -- case-insensitive lookup, answering with the canonical spelling ----------------------

    @cached_property
    def _predicate_index(self) -> dict[str, str]:
        return names.index(self.predicates)

    @cached_property
    def _action_index(self) -> dict[str, str]:
        return names.index(self.actions)

    @cached_property
    def _type_index(self) -> dict[str, str]:
        return names.index(self.types)

    @cached_property
    def _constant_index(self) -> dict[str, str]:
        return names.index(self.constants)

    def predicate_name(self, name: str) -> str | None:
        """The canonical spelling of a predicate (`canNOTreach` -> `CanNotReach`), or None."""
        return names.lookup(self._predicate_index, name)

    def action_name(self, name: str) -> str | None:
        return names.lookup(self._action_index, name)

    def type_name(self, name: str) -> str | None:
        return names.lookup(self._type_index, name)

    def constant_name(self, name: str) -> str | None:
        return names.lookup(self._constant_index, name)

    def action(self, name: str) -> ActionSchema | None:
        canonical = self.action_name(name)
        return self.actions[canonical] if canonical else None

    def predicate_params(self, name: str) -> tuple[TypedParam, ...] | None:
        canonical = self.predicate_name(name)
        return self.predicates[canonical] if canonical else None

    # -- types ------------------------------------------------------------------------------

    def ancestors(self, type_name: str) -> list[str]:
        """The type itself, then its parents up to `object` (canonical spellings)."""
        chain: list[str] = []
        current = self.type_name(type_name)
        while current is not None and current not in chain:
            chain.append(current)
            current = self.types.get(current)
        return chain

    @cached_property
    def _subtype_answers(self) -> dict[tuple[str, str], bool]:
        return {}  # (child, parent) as asked -> answer: a problem asks the same few pairs per fact

    def is_subtype(self, child: str, parent: str) -> bool:
        """True when an object of type `child` may fill a parameter of type `parent`."""
        answers = self._subtype_answers
        answer = answers.get((child, parent))
        if answer is None:
            wanted = self.type_name(parent)
            answer = answers[(child, parent)] = wanted is not None and wanted in self.ancestors(child)
        return answer

    def subtypes(self, type_name: str) -> list[str]:
        """All declared types that are `type_name` or below it, in declaration order."""
        return [candidate for candidate in self.types if self.is_subtype(candidate, type_name)]

    def predicate_signature(self, name: str) -> str:
        """`(At ?obj - item ?loc - location)`, for messages and prompts."""
        canonical = self.predicate_name(name) or name
        params = self.predicates.get(canonical, ())
        return "(" + " ".join([canonical, *(str(param) for param in params)]) + ")"
