"""Atoms and literals: the facts that problems, action schemas and plan states are made of.

An `Atom` is a predicate applied to arguments (object names in problems and states, `?variables`
in action schemas). Names are stored in their canonical spelling (the domain's or the problem's
declaration), so atoms compare exactly; readers are responsible for canonicalising.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping


@dataclass(frozen=True, order=True)
class Atom:
    """A predicate with its arguments, e.g. `(At apple tray)`; hashable and ordered."""

    predicate: str
    args: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.args, tuple):
            object.__setattr__(self, "args", tuple(self.args))

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"

    def substitute(self, binding: Mapping[str, str]) -> "Atom":
        """Replace variables by the objects bound to them (grounding a schema atom)."""
        return Atom(self.predicate, tuple(binding.get(arg, arg) for arg in self.args))

    def key(self) -> tuple[str, ...]:
        """Case-insensitive identity, for comparing atoms from differently spelled sources."""
        return (self.predicate.lower(), *(arg.lower() for arg in self.args))


@dataclass(frozen=True, order=True)
class Literal:
    """An atom or its negation, e.g. `(not (CanNotReach a_bot knife knife_holder))`."""

    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"

    def negated(self) -> "Literal":
        return Literal(self.atom, not self.positive)

    def holds_in(self, state: "frozenset[Atom] | set[Atom]") -> bool:
        """True when the literal is satisfied by a state (closed world: absent means false)."""
        return (self.atom in state) == self.positive

    def substitute(self, binding: Mapping[str, str]) -> "Literal":
        return Literal(self.atom.substitute(binding), self.positive)

    def key(self) -> tuple[object, ...]:
        return (self.positive, *self.atom.key())


def sorted_atoms(atoms: Iterable[Atom]) -> list[Atom]:
    """Atoms in a stable, readable order: by predicate (case-insensitively), then arguments."""
    return sorted(atoms, key=lambda atom: (atom.key(), atom))
