"""A revision being built, and the edits every rule of the rules reviser shares.

Each rule edits a `Draft` and writes a note for every fact it adds or removes; `Draft.done()`
makes the finished `Edit`, adding the note that nothing changed when nothing did, so no rule can
change the problem silently or leave it unchanged without saying so.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Sequence

from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem

__all__ = [
    "CAN_NOT_REACH",
    "Draft",
    "Edit",
    "drop_objects",
    "parse_latest",
    "parsed",
    "reach_facts",
    "replace_problem",
    "withdrawn_reach_facts",
]

CAN_NOT_REACH = "CanNotReach"


@dataclass(frozen=True)
class Edit:
    """What the rules reviser did to the problem: the revised text, the facts added and removed,
    and why (the notes go into the episode record). Not a proposer's answer: `RulesInterpreter`
    makes its `Proposal` from it; `changed`, `added` and `removed` are for the reviser's callers.

    `error` is set when no usable problem could be produced; `infeasible` when the problem is
    fine but the task cannot be done as instructed (e.g. the object does not fit the location
    the instruction names), so retrying the same problem is pointless.
    """

    problem_text: str
    added: tuple[Atom, ...] = ()
    removed: tuple[Atom, ...] = ()
    notes: tuple[str, ...] = ()
    changed: bool = False
    error: str | None = None
    infeasible: str | None = None


@dataclass
class Draft:
    """A revision being built."""

    text: str
    notes: list[str] = field(default_factory=list)
    added: list[Atom] = field(default_factory=list)
    removed: list[Atom] = field(default_factory=list)
    changed: bool = False
    error: str | None = None
    infeasible: str | None = None

    def done(self) -> Edit:
        """The finished revision; says so when the problem is unchanged."""
        if not self.changed:
            self.notes.append("the revised problem is identical to the previous one")
        return Edit(self.text, tuple(self.added), tuple(self.removed), tuple(self.notes), self.changed,
                    self.error, self.infeasible)


def parsed(text: str, domain: Domain) -> Problem | None:
    """The problem a text describes, or None if it does not parse."""
    return parse_problem(text, domain).problem


def parse_latest(draft: Draft, domain: Domain) -> Problem | None:
    """The problem to revise; when it does not parse, the draft's error says why."""
    result = parse_problem(draft.text, domain)
    if result.problem is None:
        draft.error = "the problem to revise does not parse: " + "; ".join(issue.render() for issue in result.issues[:3])
        draft.notes.append(draft.error)
    return result.problem


def replace_problem(draft: Draft, problem: Problem) -> None:
    """Make `problem` the draft's text (written canonically); a rewrite to the same text is no change."""
    text = write_problem(problem)
    draft.changed = draft.changed or text != draft.text
    draft.text = text


def reach_facts(problem: Problem, domain: Domain) -> set[Atom]:
    name = domain.predicate_name(CAN_NOT_REACH) or CAN_NOT_REACH
    return {atom for atom in problem.init if atom.predicate == name}


def withdrawn_reach_facts(chain: Sequence[str], latest: Problem, domain: Domain) -> set[Atom]:
    """CanNotReach facts that an earlier problem of the chain had and the latest no longer has."""
    earlier: set[Atom] = set()
    for text in chain[:-1]:
        problem = parsed(text, domain)
        if problem is not None:
            earlier |= reach_facts(problem, domain)
    return earlier - latest.init


def drop_objects(draft: Draft, problem: Problem, names: Iterable[str], why: str) -> None:
    """Remove objects and every initial fact and goal literal that mentions them, a note for each.

    A goal left empty is an error: there is nothing left to plan for.
    """
    unknown = list(dict.fromkeys(names))
    gone = set(unknown)
    init = frozenset(atom for atom in problem.init if not gone & set(atom.args))
    goal = tuple(literal for literal in problem.goal if not gone & set(literal.atom.args))
    objects = {name: kind for name, kind in problem.objects.items() if name not in gone}
    replace_problem(draft, Problem(problem.name, problem.domain_name, objects, init, goal, problem.requirements))
    for name in unknown:
        draft.notes.append(f"dropped object {name}: {why}")
    for atom in sorted(problem.init - init):
        draft.removed.append(atom)
        draft.notes.append(f"removed {atom} from the initial state: it mentions a dropped object")
    for literal in problem.goal:
        if literal not in goal:
            draft.removed.append(literal.atom)
            draft.notes.append(f"removed {literal} from the goal: it mentions a dropped object")
    if not goal:
        draft.error = "no goal is left after dropping the unknown objects"
        draft.notes.append(draft.error)
