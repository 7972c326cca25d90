"""Declarative, polite and purpose forms of the instruction grammar (a mixin of the parser).

Besides imperatives ("put the apple on the plate"), an instruction may state the wished-for end
state; the goals are the same literals::

    declarative := wish items state                         "I'd like the banana in the bowl"
                 | MODAL items ["be"] state                 "Could the eggplant be sliced?"
                 | items MODAL state                        "The carrot should end up on the plate"
                 | location MODAL ["end up" | "be"] HOLD items  "The board must end up holding the carrot"
                 | KEEP location FREE "by" GERUND-clause    "Leave the tray empty by putting the cucumber on the plate"
    wish        := "i'd like" | "i would like" | "i want" | "i need" | "we'd like" | ...
    MODAL       := "should" | "must" | "has to" | "needs to" | "is to" | "will" | "could" | "can" | ...
    state       := ["to"] ["end up" | "be" | "go" | "get" | "sit" | "stay"] [PARTICIPLE]
                   (destination | SLICED [slice-result] [how] ["and" ["be"] PARTICIPLE destination])
    HOLD        := "holding" | "hold" | "contain" | "containing" | "have" | "with"

The purpose form yields the goal of its imperative only; whether that goal empties the location
is checked against the scene and written as a note (no goal is added for it).
"""

from __future__ import annotations

from vilain_tamp.interpreter.lexicon import (
    AT, FREE_WORDS, GERUNDS, ROLE_FOOD, ROLE_ITEM, ROLE_LOCATION, SERVED, SLICED, SLICED_WORDS, InstructionError,
)
from vilain_tamp.interpreter.noun_phrases import _EXPECT_DEST, _Fail, _Phrase
from vilain_tamp.symbolic.logic import Atom, Literal

_WISHES: tuple[tuple[str, ...], ...] = (
    ("i", "would", "like"), ("we", "would", "like"), ("i'd", "like"), ("we'd", "like"), ("i", "want"),
    ("we", "want"), ("i", "need"), ("we", "need"),
)
_QUESTION_MODALS: tuple[tuple[str, ...], ...] = (("could",), ("can",), ("would",), ("will",), ("should",), ("may",),
                                                  ("shall",), ("must",))
_MODALS: tuple[tuple[str, ...], ...] = (
    ("is", "going", "to"), ("are", "going", "to"), ("ought", "to"), ("has", "to"), ("have", "to"), ("needs", "to"),
    ("need", "to"), ("is", "to"), ("are", "to"), ("should",), ("must",), ("will",), ("shall",), ("can",),
)
_STATE_LEADS: tuple[tuple[str, ...], ...] = (("end", "up"), ("be",), ("go",), ("get",), ("sit",), ("stay",), ("land",))
_PUT_PARTICIPLES = frozenset({"put", "placed", "moved", "brought", "transferred", "set", "carried", "dropped",
                              "relocated", "kept", "left", "taken"})
_SLICE_PARTICIPLES = SLICED_WORDS | frozenset({"cut", "halved", "diced"})
_HOLD: tuple[tuple[str, ...], ...] = (("end", "up", "holding"), ("end", "up", "containing"), ("end", "up", "with"),
                                      ("be", "holding"), ("be", "containing"), ("holding",), ("hold",), ("contain",),
                                      ("containing",), ("have",), ("receive",), ("get",))
_KEEPS: tuple[tuple[str, ...], ...] = (("leave",), ("keep",), ("make",))

_EXPECT_MODAL = "what should become of it ('should', 'must', 'has to' or 'needs to' and e.g. 'be on the plate')"
_EXPECT_STATE = "where it should end up ('on', 'in' ... and a location) or 'sliced'"
_EXPECT_HOLD = "what it should hold ('holding', 'hold' or 'contain' and an item)"
_EXPECT_BY = "'by' and what to do (e.g. 'by putting the cucumber on the plate')"


class _ClauseForms:
    """Declarative clauses; the parser's state and helpers live in `instructions._Parser`."""

    def declarative(self) -> bool:
        """Read a declarative clause here; False (nothing consumed, no expectation kept) if none starts."""
        if self.accept_any(_WISHES) is not None:
            items = self.noun_list(ROLE_ITEM)
            self.state(items)
            return True
        if self.accept_any(_KEEPS) is not None:
            self.purpose()
            return True
        save, far = self.pos, (self.far_pos, list(self.far_expected))
        if self.accept_any(_QUESTION_MODALS) is not None:
            items = self.subject(ROLE_ITEM)
            if items is not None:
                self.state(items)
                return True
            self.pos, (self.far_pos, self.far_expected) = save, far
            return False
        location = self.subject(ROLE_LOCATION, quiet=True)
        if location is not None and len(location.names) == 1 and self.modal_hold():
            items = self.noun_list(ROLE_ITEM)
            self.emit_put(items, location)
            while self.continuation(self.emit_put, ROLE_ITEM):
                pass
            return True
        self.pos, (self.far_pos, self.far_expected) = save, far
        items = self.subject(ROLE_ITEM)
        if items is None:
            self.pos, (self.far_pos, self.far_expected) = save, far
            return False
        if self.accept_any(_MODALS) is None:
            self.fail(_EXPECT_MODAL)
        self.state(items)
        return True

    def subject(self, role: str, quiet: bool = False) -> _Phrase | None:
        """The noun phrase a declarative starts with, or None; `quiet` turns resolution errors into None."""
        save = self.pos
        try:
            return self.noun_list(role)
        except _Fail:
            self.pos = save
            return None
        except InstructionError:
            if not quiet:
                raise
            self.pos = save
            return None

    def modal_hold(self) -> bool:
        save = self.pos
        if self.accept_any(_MODALS) is not None and self.accept_any(_HOLD) is not None:
            return True
        self.pos = save
        return False

    def state(self, items: _Phrase) -> None:
        """Where the items should end up, or that they should be sliced (and served)."""
        self.accept("to")
        self.accept_any(_STATE_LEADS)
        participle = self.peek() if self.peek() in _PUT_PARTICIPLES | {"served"} else None
        if participle is not None:
            self.pos += 1
        elif self.peek() in _SLICE_PARTICIPLES:
            self.pos += 1
            self.sliced_state(items)
            return
        destination = self.destination(items)
        if destination is None:
            self.fail(_EXPECT_DEST if participle else _EXPECT_STATE)
        if participle == "served":
            self.emit_serve(items, destination)
            return
        self.emit_put(items, destination)
        while self.continuation(self.emit_put, ROLE_ITEM):
            pass

    def sliced_state(self, items: _Phrase) -> None:
        for name in items.names:
            self.check_role(name, ROLE_FOOD, items.text)
        self.slice_result()
        self.slice_adjuncts()
        self.commit(items)
        for name in items.names:
            self.add(Literal(Atom(SLICED, (name,))))
            self.sliced.add(name)
        self.last_items = list(items.names)
        self.last_sliced = list(items.names)
        save = self.pos  # "... sliced and served in the bowl"
        if self.accept("and"):
            self.accept("then")
            self.accept("be")
            if self.peek() in _PUT_PARTICIPLES | {"served"}:
                self.pos += 1
                destination = self.destination(items)
                if destination is not None:
                    self.emit_serve(items, destination)
                    return
        self.pos = save

    def purpose(self) -> None:
        """"leave the tray empty by putting the cucumber on the plate": the goal of the imperative."""
        start = self.pos - 1
        location = self.noun_phrase(ROLE_LOCATION)
        if location is None:
            raise _Fail()
        if self.peek() not in FREE_WORDS:
            self.fail("'empty' or 'free'")
        self.pos += 1
        if not self.accept("by"):
            self.fail(_EXPECT_BY)
        if self.peek() not in GERUNDS:
            self.fail("what to do, as a verb in -ing ('putting', 'moving', 'slicing')")
        words = self.text(start, self.pos - 1)
        before = len(self.literals)
        self.clause(gerund=True)
        self.commit(location)
        if len(location.names) != 1:
            self.fail(f"one place to leave empty ('{words}' names {len(location.names)} places: say which one)")
        (where,) = location.names
        on_it = [name for name, at in self.locations_of_items.items() if at == where]
        moved = {
            literal.atom.args[0]
            for literal in self.literals[before:]
            if literal.atom.predicate in (AT, SERVED) and literal.atom.args[1] != where
        }
        kept = [name for name in on_it if name not in moved]
        if kept:
            self.notes.append(f"'{words}': the goal moves nothing of {', '.join(kept)} off {where}, so {where} may "
                              "not end up empty; no goal was added for it")
        else:
            self.notes.append(f"'{words}': the goal takes everything on {where} ({', '.join(on_it) or 'nothing'}) "
                              "elsewhere")
