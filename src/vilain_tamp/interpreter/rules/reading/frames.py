"""What an instruction asks for, as frames over the scene's objects, before any PDDL is written.

Each clause of an instruction becomes zero or more frames; `time` orders them as the words do
("then", "after", "before", "first"), which decides what a placement means (a food placed after
it is sliced is served) and which of two places of one object is its last. `words` is the text
the frame came from, for notes and errors.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Frame", "Move", "Slice", "Serve", "Keep", "Clear", "Evict"]


@dataclass(frozen=True)
class Frame:
    time: float
    words: str


@dataclass(frozen=True)
class Move(Frame):
    """Move `items` to `place`; `sliced` are meant as their slices ("the cucumber slices")."""

    items: tuple[str, ...]
    place: str
    sliced: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Slice(Frame):
    foods: tuple[str, ...]


@dataclass(frozen=True)
class Serve(Frame):
    """Serve the slices of `foods` at `place`."""

    foods: tuple[str, ...]
    place: str


@dataclass(frozen=True)
class Keep(Frame):
    """Keep `items` where they are now (`place` None) or at `place` ("keep the apple on the plate")."""

    items: tuple[str, ...]
    place: str | None = None


@dataclass(frozen=True)
class Clear(Frame):
    """Empty `place`: satisfied by the plan a placement there needs, or by moving what is on it.

    `means` is set when the instruction says how ("by putting the cucumber on the tray"): then the
    stated means are the goal and the note says whether they empty the place."""

    place: str
    means: bool = False


@dataclass(frozen=True)
class Evict(Frame):
    """Take `items` off their place ("move the tomato out of the way"); `stated` when the words only
    describe it ("the tomato is in the way") rather than ask for it."""

    items: tuple[str, ...]
    stated: bool = False
