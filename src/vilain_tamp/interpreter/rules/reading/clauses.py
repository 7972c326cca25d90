"""Where one request ends and the next begins, and in which order they happen.

Sentence marks and order words ("then", "after that", "first") always end a clause; "and",
"but" and commas end one only when a new request starts after them: a verb ("... and slice
it"), an order word, "there is", or a new subject with its verb ("... and the carrot should be
sliced"). Otherwise they join inside the clause: items ("the carrot and the cucumber") or an
elliptical repetition ("... and the tomato in the bowl"). Two verbs joined before their object
share it ("slice and serve the cucumber"). "after", "once", "before" open a subordinate clause,
fronted ("After slicing it, ...") or not ("..., before serving it"); its time is set against the
clause it belongs to. `time` is what assembly orders frames by.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vilain_tamp.interpreter.rules.reading.units import (
    AND,
    BUT,
    BY,
    CLEFT,
    COMMA,
    DEST,
    EXIST,
    FILLER,
    GLUE_WORD,
    IN_WAY,
    MENTION,
    NOT,
    ORDER_WORD,
    SOURCE,
    STOP,
    SUB,
    VERB,
    Unit,
)
from vilain_tamp.interpreter.rules.reading.words import BASE, GERUND, PARTICIPLE

__all__ = ["Clause", "split"]

_JOINERS = (AND, BUT, COMMA)


@dataclass
class Clause:
    """The units of one request and how it is ordered against the others."""

    units: list[Unit] = field(default_factory=list)
    relation: str = "and"  # "and" (as written), "then", "earlier"; or for a subordinate clause "after"/"before"
    sub: bool = False
    fronted: bool = False
    first: bool = False  # "clear the plate first"
    time: float = 0.0

    @property
    def start(self) -> int:
        return self.units[0].start if self.units else 0

    def has_verb(self) -> bool:
        return any(unit.kind == VERB for unit in self.units)

    def causative(self) -> bool:
        """"get the apple cut": the verb after the object is the action, not a new request."""
        verbs = [unit for unit in self.units if unit.kind == VERB]
        return len(verbs) == 1 and verbs[0].verb_of().causative and not any(unit.kind == DEST for unit in self.units)

    def has_mention_after_verb(self) -> bool:
        seen_verb = False
        for unit in self.units:
            seen_verb = seen_verb or unit.kind == VERB
            if seen_verb and unit.kind == MENTION:
                return True
        return False


def _skip(units: list[Unit], at: int) -> int:
    while at < len(units) and units[at].kind in (GLUE_WORD, FILLER, NOT):
        at += 1
    return at


def _new_subject(units: list[Unit], at: int) -> bool:
    """A mention (or a list of them) followed by its own verb, modal or "is in the way"."""
    while at < len(units) and units[at].kind == MENTION:
        at += 1
        if at + 1 < len(units) and units[at].kind in (AND, COMMA) and units[at + 1].kind == MENTION:
            at += 1
    return at < len(units) and units[at].kind in (GLUE_WORD, VERB, IN_WAY, CLEFT, NOT)


def _starts_request(units: list[Unit], at: int, current: Clause, joiner: Unit) -> bool:
    """Whether the units from `at` (after `joiner`) begin a new request rather than continue this one."""
    if current.units and current.units[0].kind in (DEST, SOURCE) and not current.has_verb():
        return False  # "On the plate, put the apple": a place said first
    if not any(unit.kind in (VERB, MENTION, DEST, SOURCE, EXIST) for unit in current.units):
        return False  # "could you, please, put ...": nothing asked yet, the words lead into the request
    ahead = _skip(units, at)
    if ahead >= len(units):
        return False
    unit = units[ahead]
    if unit.kind in (ORDER_WORD, SUB, EXIST):
        return True
    if unit.kind == VERB:
        if unit.verb_of().form == PARTICIPLE and joiner.kind == COMMA and current.has_verb():
            return False  # "serve the apple, sliced, on the plate"
        if joiner.kind == AND and current.has_verb() and not current.has_mention_after_verb() and ahead == at:
            return False  # "slice and serve the cucumber": two verbs, one object
        return True
    if unit.kind == MENTION:
        return ahead > at or _new_subject(units, ahead)  # "..., but I want the apple there": a new wish
    return False


def split(units: list[Unit]) -> list[Clause]:
    """The clauses of the units (fillers and arm phrases already taken out), with their times."""
    clauses: list[Clause] = []
    current = Clause()

    def close(next_relation: str) -> None:
        nonlocal current
        if all(unit.kind in _JOINERS for unit in current.units):
            current.units = []  # only commas and "and" left of a greeting ("Hi robot, when you can, ...")
        if current.units:
            clauses.append(current)
            current = Clause(relation=next_relation)
        elif next_relation != "and":  # ". After that, put ...": the order word holds over the comma
            current.relation = next_relation

    at = 0
    while at < len(units):
        unit = units[at]
        if unit.kind == STOP:
            close("and")
        elif unit.kind == ORDER_WORD:
            if unit.value == "first" and current.units:
                current.first = True
            else:
                value = "and" if unit.value == "first" else unit.value
                close(value if current.units or clauses else "and")
        elif unit.kind == SUB:
            fronted = not current.units
            close(unit.value)
            current.sub, current.fronted = True, fronted
        elif unit.kind in _JOINERS and _starts_request(units, at + 1, current, unit):
            close("and")
        elif unit.kind == VERB and unit.verb_of().form in (BASE, GERUND) and current.has_mention_after_verb() and \
                units[at - 1].kind != BY and not current.causative():
            negations: list[Unit] = []  # "... without moving the knife": the "not" goes with the new request
            while current.units and current.units[-1].kind == NOT:
                negations.insert(0, current.units.pop())
            close("and")  # two requests side by side: "after slicing the apple serve it"
            current.units.extend(negations + [unit])
        elif unit.kind == EXIST and current.units:
            close("and")
            current.units.append(unit)
        else:
            current.units.append(unit)
        at += 1
    close("and")
    _times(clauses)
    return clauses


def _times(clauses: list[Clause]) -> None:
    """Order the clauses: as written, unless a subordinate, "before that" or "first" says otherwise."""
    for index, clause in enumerate(clauses):
        clause.time = float(index)
    for index, clause in enumerate(clauses):
        if clause.sub and clause.relation == "before":
            main = _main_of(clauses, index)
            if main is not None:
                clause.time = main.time + 0.5
        elif clause.sub and clause.relation == "after" and not clause.fronted and index > 0:
            clause.time = clauses[index - 1].time - 0.5
        elif clause.relation == "earlier" and index > 0:
            clause.time = clauses[index - 1].time - 0.5
        if clause.first and index > 0:
            clause.time = min(other.time for other in clauses) - 0.5


def _main_of(clauses: list[Clause], index: int) -> Clause | None:
    clause = clauses[index]
    if clause.fronted:
        return next((other for other in clauses[index + 1:] if not other.sub), None)
    return next((other for other in reversed(clauses[:index]) if not other.sub), None)
