"""What a revision changed: objects, initial facts and goal of a problem against the one before.

Corrective planning revises the previous problem from the previous attempt's feedback, so each
added or removed fact is explained by that feedback; the interpreter's notes usually name the
fact they added ("added (CanNotReach a_bot carrot plate2): serve_food by a_bot failed at step
7 ..."), and that note is kept with the fact. Problems are compared as parsed facts (so
reordering is no change); a problem that does not parse is compared line by line instead.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field

from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.logic import sorted_atoms
from vilain_tamp.symbolic.problem.parse import parse_problem

__all__ = ["FactChange", "ProblemDiff", "diff_problems", "problem_facts"]

SECTIONS = ("objects", "init", "goal")


@dataclass(frozen=True)
class FactChange:
    """One fact added to or removed from a section, with the note that explains it, if any."""

    section: str  # objects, init or goal
    change: str  # added or removed
    fact: str
    note: str = ""


@dataclass
class ProblemDiff:
    """The changes from one problem to the next (`lines` only when one of them does not parse)."""

    changes: list[FactChange] = field(default_factory=list)
    lines: list[str] = field(default_factory=list)

    @property
    def empty(self) -> bool:
        return not self.changes and not self.lines

    def of(self, section: str, change: str) -> list[FactChange]:
        return [c for c in self.changes if c.section == section and c.change == change]


def problem_facts(text: str, domain: Domain | None = None) -> dict[str, list[str]] | None:
    """The problem's objects (`name - type`), initial facts and goal literals as text; None if
    it does not parse."""
    if not text.strip():
        return None
    parsed = parse_problem(text, domain or load_domain())
    problem = parsed.problem
    if problem is None:
        return None
    return {
        "objects": [f"{name} - {kind}" for name, kind in problem.objects.items()],
        "init": [str(atom) for atom in sorted_atoms(problem.init)],
        "goal": [str(literal) for literal in problem.goal],
    }


def _note_for(fact: str, notes: list[str]) -> str:
    """The first note that names the fact (PDDL names compare case-insensitively)."""
    wanted = fact.lower()
    bare = wanted.split(" - ")[0]
    for note in notes:
        lowered = note.lower()
        if wanted in lowered or (" - " in wanted and f" {bare} " in f" {lowered} "):
            return note
    return ""


def diff_problems(previous: str, current: str, notes: list[str] | None = None,
                  domain: Domain | None = None) -> ProblemDiff:
    """Facts added and removed from `previous` to `current`, each with the note naming it."""
    notes = notes or []
    before, after = problem_facts(previous, domain), problem_facts(current, domain)
    if before is None or after is None:
        lines = [line for line in difflib.unified_diff(previous.splitlines(), current.splitlines(), "previous",
                                                       "this attempt", lineterm="", n=1)]
        return ProblemDiff(lines=lines)
    changes = []
    for section in SECTIONS:
        old = {fact.lower(): fact for fact in before[section]}
        new = {fact.lower(): fact for fact in after[section]}
        changes += [FactChange(section, "added", fact, _note_for(fact, notes)) for key, fact in new.items() if key not in old]
        changes += [FactChange(section, "removed", fact, _note_for(fact, notes)) for key, fact in old.items() if key not in new]
    return ProblemDiff(changes)
