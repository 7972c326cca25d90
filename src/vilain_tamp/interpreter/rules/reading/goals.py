"""From frames to PDDL goal literals, in the order the instruction's steps happen.

A move of a food that is sliced before it (in time, not in the text) serves its slices; a move
before the slicing is an `At` goal ("put the cucumber on the board and slice it"). Serving asks for
the slices, so it adds `isSliced`. A later place of an object replaces an earlier one when the
steps are ordered ("..., then put it on the tray": only where it ends is a goal) and is refused as
a contradiction when they are not. "Keep" adds the item's place now; "clear" and "take it out of
the way" add no literal: they hold when a placement needs the place free (the plan of the
obstacle tasks moves the occupant) or when the goal moves the occupant, and otherwise the reader
asks where the occupant should go. Every such reading is a note.
"""

from __future__ import annotations

from vilain_tamp.interpreter.rules.lexicon import AT, SERVED, SLICED, InstructionError
from vilain_tamp.interpreter.rules.reading.frames import Clear, Evict, Frame, Keep, Move, Serve, Slice
from vilain_tamp.interpreter.rules.reading.references import SceneView
from vilain_tamp.symbolic.logic import Atom, Literal

__all__ = ["goal_literals"]


class _Goals:
    def __init__(self, view: SceneView, ordered: bool, notes: list[str]) -> None:
        self.view, self.ordered, self.notes = view, ordered, notes
        self.literals: list[Literal] = []
        self.sliced: set[str] = set()

    def note(self, text: str) -> None:
        if text not in self.notes:
            self.notes.append(text)

    def add(self, literal: Literal) -> None:
        if literal in self.literals:
            return
        atom = literal.atom
        earlier = next((old for old in self.literals if atom.predicate == AT and old.atom.predicate == AT
                        and old.atom.args[0] == atom.args[0]), None)
        if earlier is not None:
            obj, before, after = atom.args[0], earlier.atom.args[1], atom.args[1]
            if not self.ordered:
                raise InstructionError(
                    f"the instruction asks for the {obj} both at the {before} and at the {after}; an object can be at "
                    f"one place only (to move it on, say 'then': 'put the {obj} on the {before}, then put it on the "
                    f"{after}')")
            self.literals.remove(earlier)
            self.note(f"the {obj} goes to the {before} first and then to the {after}: only where it ends is a goal "
                      f"({atom})")
        self.literals.append(literal)

    def serve(self, name: str, place: str) -> None:
        kind = self.view.objects.get(name)
        if kind != "food":
            raise InstructionError(f"only foods can be served as slices, but {name} is a {kind}")
        sliced = Literal(Atom(SLICED, (name,)))
        if sliced not in self.literals:
            self.note(f"serving {name} needs its slices, so the goal also asks {sliced}")
            self.add(sliced)
            self.sliced.add(name)
        self.add(Literal(Atom(SERVED, (name, place))))

    def move(self, frame: Move) -> None:
        for name in frame.items:
            if name in frame.sliced or name in self.sliced:
                self.serve(name, frame.place)
                continue
            self.add(Literal(Atom(AT, (name, frame.place))))
            if self.view.locations_of_items.get(name) == frame.place:
                self.note(f"{name} is already at {frame.place}; the goal (At {name} {frame.place}) holds now")

    def places_of(self, name: str) -> set[str]:
        """Where the goal puts `name` (At or Served)."""
        return {literal.atom.args[1] for literal in self.literals
                if literal.atom.predicate in (AT, SERVED) and literal.atom.args[0] == name}

    def incoming(self, place: str) -> list[str]:
        """Items the goal stands at `place` (At: the place must be free for them)."""
        return [literal.atom.args[0] for literal in self.literals
                if literal.atom.predicate == AT and literal.atom.args[1] == place]

    def occupants(self, place: str) -> list[str]:
        return [name for name, at in self.view.locations_of_items.items() if at == place]


def goal_literals(frames: list[Frame], view: SceneView, ordered: bool, notes: list[str]) -> list[Literal]:
    """The goal of the frames (`ordered`: the instruction orders its steps in time)."""
    goals = _Goals(view, ordered, notes)
    for frame in sorted(frames, key=lambda frame: frame.time):
        if isinstance(frame, Slice):
            for name in frame.foods:
                goals.add(Literal(Atom(SLICED, (name,))))
                goals.sliced.add(name)
        elif isinstance(frame, Serve):
            for name in frame.foods:
                goals.serve(name, frame.place)
        elif isinstance(frame, Move):
            goals.move(frame)
    for frame in frames:
        if isinstance(frame, Keep):
            _keep(goals, frame)
    for frame in frames:
        if isinstance(frame, Clear):
            _clear(goals, frame)
        elif isinstance(frame, Evict):
            _evict(goals, frame)
    return goals.literals


def _keep(goals: _Goals, frame: Keep) -> None:
    for name in frame.items:
        now = goals.view.locations_of_items.get(name)
        place = frame.place or now
        if place is None:
            raise InstructionError(f"'{frame.words}': the reader does not know where the {name} is, so it cannot keep it "
                                   "there", words=frame.words)
        touched = [literal for literal in goals.literals if name in literal.atom.args]
        if any(literal.atom != Atom(AT, (name, place)) for literal in touched):
            raise InstructionError(f"'{frame.words}' asks to leave the {name} at the {place}, but the instruction also "
                                   f"asks {' '.join(str(literal) for literal in touched)}", words=frame.words)
        others = [other for other in goals.incoming(place) if other != name]
        if others:
            raise InstructionError(f"the {place} holds the {name}, which is to stay, so the {others[0]} cannot go there; "
                                   "say where it should go instead", words=frame.words)
        goals.add(Literal(Atom(AT, (name, place))))
        if place == now:
            goals.note(f"'{frame.words}' stays where it is: the goal keeps (At {name} {place})")
        else:
            goals.note(f"'{frame.words}': the {name} is at the {now} now; the goal puts it at the {place}")


def _clear(goals: _Goals, frame: Clear) -> None:
    place = frame.place
    on_it = goals.occupants(place)
    moved = {name for name in on_it if goals.places_of(name) - {place}}
    kept = [name for name in on_it if name not in moved]
    if frame.means:  # "leave the tray empty by putting ...": the means are the goal
        if kept:
            goals.note(f"'{frame.words}': the goal moves nothing of {', '.join(kept)} off {place}, so {place} may not "
                       "end up empty; no goal was added for it")
        else:
            goals.note(f"'{frame.words}': the goal takes everything on {place} ({', '.join(on_it) or 'nothing'}) "
                       "elsewhere")
        return
    if not kept:
        goals.note(f"'clear {frame.words}': {place} is clear " + ("already" if not on_it else
                   f"once the goal has moved {', '.join(on_it)}"))
        return
    incoming = goals.incoming(place)
    if incoming:
        goals.note(f"'clear {frame.words}': (At {incoming[0]} {place}) needs {place} free, so the plan takes "
                   f"{', '.join(kept)} off it first, as in the obstacle tasks; no other goal is needed")
        return
    raise InstructionError(f"'clear {frame.words}' does not say where the {kept[0]} should go, and nothing else the "
                           f"instruction asks needs {place} free; say e.g. 'put the {kept[0]} on the tray'",
                           words=frame.words)


def _evict(goals: _Goals, frame: Evict) -> None:
    for name in frame.items:
        if goals.places_of(name) - {goals.view.locations_of_items.get(name)}:
            continue  # the goal puts it elsewhere
        where = goals.view.locations_of_items.get(name)
        incoming = goals.incoming(where) if where is not None else []
        if incoming:
            goals.note(f"'{frame.words}' makes way for the {incoming[0]}: (At {incoming[0]} {where}) needs {where} free, "
                       f"so the plan moves the {name} off it; no other goal is needed")
        elif frame.stated:
            goals.note(f"'{frame.words}' is in the way of nothing the goal asks; the plan moves it only if it must")
        else:
            raise InstructionError(f"'{frame.words}': the reader does not know where the {name} should go; say e.g. "
                                   f"'put the {name} on the tray'", words=frame.words)
