"""An object that comes to rest nowhere in its target -> the goal moved, or the task declared infeasible.

The motion level judges a place by physics (motion/placement.py) and reports the cause as a kind
of `PLACEMENT_KINDS`: the object slides off the location, rests on its rim, falls out of it, or
there is no room beside what is there. No arm and no other motion changes that (a 17 cm carrot
rests on the rim of a 16 cm bowl whoever puts it there), so a reach fact would only send the
planner round the arms. A place that fails for want of room because the location already holds
objects the problem calls it free of (its `isNotFree` fact missing) is a wrong initial state, not
a wrong goal: the fact is added (and the occupants' `At` where the problem places them nowhere),
so the planner clears the location first. Otherwise what may change depends on who chose the
location:

- the goal does not ask for the object there (the planner chose it, e.g. to clear a way): no arm
  may put it there (`CanNotReach` for every arm);
- the goal asks for it and the instruction names that location: the task cannot be done as
  instructed; the goal is kept and `Draft.infeasible` says so, so the pipeline can stop;
- the goal asks for it but the instruction leaves the location open ("put the carrot away",
  "somewhere else than the tray"): the goal moves to another free location, never to one the
  instruction names, nor to one already reported too small for the object.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from vilain_tamp.contract.failures import PLACEMENT_KINDS, FailureKind
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.contract.measures import FitMeasure
from vilain_tamp.interpreter.rules.revision.draft import CAN_NOT_REACH, Draft, parse_latest, replace_problem
from vilain_tamp.interpreter.rules.revision.reach import add_reach_facts
from vilain_tamp.interpreter.rules.revision.wording import family_of, location_words
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.value import Problem

__all__ = ["Fit", "read_fit", "revise_for_fit"]

AT, SERVED, NOT_FREE, TOOL_HOLDER, WORKSPACE = "At", "Served", "isNotFree", "ToolHolder", "isWorkspace"


@dataclass(frozen=True)
class Fit:
    """An object that comes to rest nowhere in a location, with the physical cause (`comment`) and
    the sizes the motion level measured."""

    obj: str
    location: str
    object_extent: tuple[float, ...] = ()
    usable_extent: tuple[float, ...] = ()
    comment: str = ""
    #: what already stands on the location when it is the room left, not the size, that is lacking
    occupied_by: tuple[str, ...] = ()

    def sizes(self) -> str:
        """The motion level's sentence ('the carrot rests on the rim of the bowl'), or from sizes
        alone 'the carrot (0.170 m) does not fit the bowl (0.144 m usable)'."""
        if not self.object_extent or not self.usable_extent:
            return self.comment or f"the {self.obj} does not fit the {self.location}"
        usable = self.usable_extent
        room = f"{usable[0]:.3f} m" if len(set(usable)) == 1 else " x ".join(f"{v:.3f}" for v in usable) + " m"
        return f"the {self.obj} ({max(self.object_extent):.3f} m) does not fit the {self.location} ({room} usable)"


def read_fit(feedback: Feedback) -> Fit | None:
    """The first failure of a `PLACEMENT_KINDS` kind: its object (a serving is its food, as the
    problem names it) and its location; sizes from its fit measure."""
    for failure in feedback.failures:
        if failure.kind not in PLACEMENT_KINDS:
            continue
        measure = failure.fit or FitMeasure()
        location = failure.location or measure.location or (failure.objects[1] if len(failure.objects) > 1 else None)
        occupants = measure.occupied_by if failure.kind is FailureKind.NO_ROOM or measure.no_room else ()
        if failure.objects and location:
            return Fit(failure.objects[0], location, measure.object_extent, measure.usable_extent, failure.comment,
                       occupants)
    return None


def revise_for_fit(draft: Draft, feedback: Feedback, earlier: Sequence[Feedback], chain: Sequence[str],
                   domain: Domain, instruction: str | None) -> None:
    """The rule for an object that rests nowhere in its target (see the module docstring); `earlier` are the chain's earlier feedbacks."""
    problem = parse_latest(draft, domain)
    if problem is None:
        return
    fit = read_fit(feedback)
    if fit is None:
        draft.notes.append("the motion level reports an object that does not fit, but names no object and location; "
                           "nothing is changed")
        return
    obj, loc = problem.object_name(fit.obj), problem.object_name(fit.location)
    if obj is None or loc is None:
        draft.notes.append(f"{fit.sizes()}, but the problem declares no {fit.obj if obj is None else fit.location}; "
                           "nothing is changed")
        return
    fit = Fit(obj, loc, fit.object_extent, fit.usable_extent, fit.comment, fit.occupied_by)
    if feedback.failed_action == "place" and _mark_occupied(draft, problem, domain, fit):
        return
    predicates = {domain.predicate_name(name) or name for name in (AT, SERVED)}
    targets = [lit for lit in problem.goal if lit.positive and lit.atom.predicate in predicates
               and lit.atom.args == (obj, loc)]
    if not targets:
        _forbid(draft, problem, chain, domain, fit)
        return
    if instruction is None:
        _keep(draft, f"{fit.sizes()}; the rules reviser was not told the instruction, so it cannot know whether "
                     f"another location would do: the goal is kept and the task cannot be done")
        return
    locations = problem.objects_of_type(domain, "location")
    words = location_words(instruction, locations, list(problem.objects))
    if loc in words.named:
        _keep(draft, f"{fit.sizes()}; the instruction asks for the {loc}, so the goal is kept and the task cannot "
                     "be done")
        return
    chosen, skipped = _other_location(problem, domain, fit, earlier, words.named,
                                      family_of(loc) if family_of(loc) in words.families else None)
    if chosen is None:
        _keep(draft, f"{fit.sizes()}; the instruction '{instruction.strip()}' leaves the location open, but no other "
                     f"location will do ({'; '.join(skipped)}): the goal is kept and the task cannot be done")
        return
    goal = tuple(Literal(Atom(lit.atom.predicate, (obj, chosen))) if lit in targets else lit for lit in problem.goal)
    replace_problem(draft, problem.with_goal(goal))
    for lit in targets:
        moved = Atom(lit.atom.predicate, (obj, chosen))
        draft.removed.append(lit.atom)
        draft.added.append(moved)
        draft.notes.append(
            f"moved the goal {lit.atom} to {moved}: {fit.sizes()}, and the instruction '{instruction.strip()}' "
            f"does not name the {loc}; {chosen} is the first free location not known to be too small"
            + (f" (not chosen: {'; '.join(skipped)})" if skipped else "")
        )


def _mark_occupied(draft: Draft, problem: Problem, domain: Domain, fit: Fit) -> bool:
    """A place found the location holding objects the problem calls it free of: add its `isNotFree`
    (and an occupant's `At` when the problem has it nowhere). False when the problem already says
    the location is taken, or names no occupant: then the other rules decide."""
    name = domain.predicate_name
    not_free, at = name(NOT_FREE) or NOT_FREE, name(AT) or AT
    occupants = [o for o in (problem.object_name(o) for o in fit.occupied_by) if o is not None]
    occupied = Atom(not_free, (fit.location,))
    if not occupants or occupied in problem.init:
        return False
    placed = {atom.args[0] for atom in problem.init if atom.predicate == at and atom.args}
    added = [occupied] + [Atom(at, (o, fit.location)) for o in occupants if o not in placed]
    replace_problem(draft, problem.with_init_added(added))
    draft.added.extend(added)
    for fact in added:
        draft.notes.append(f"added {fact}: {fit.comment or 'the motion level finds the ' + fit.location + ' taken'}; "
                           f"the problem had the {fit.location} free")
    return True


def _keep(draft: Draft, why: str) -> None:
    draft.infeasible = why
    draft.notes.append(why)


def _forbid(draft: Draft, problem: Problem, chain: Sequence[str], domain: Domain, fit: Fit) -> None:
    """The goal does not ask for the object there: no arm may put it there."""
    because = f"{fit.sizes()}, and the goal does not ask for it there, so no arm may put it there"
    added = add_reach_facts(draft, problem, chain, domain,
                            [(robot, [(fit.obj, fit.location)], because) for robot in problem.objects_of_type(domain, "robot")])
    if not added:
        draft.notes.append(
            f"{fit.sizes()}; every ({CAN_NOT_REACH} <arm> {fit.obj} {fit.location}) fact is already in the problem "
            "or was withdrawn, so nothing is added"
        )


def _other_location(problem: Problem, domain: Domain, fit: Fit, earlier: Sequence[Feedback], named: frozenset[str],
                    family: str | None) -> tuple[str | None, list[str]]:
    """The first free location the object may go to instead, and why each other location was not chosen."""
    name = domain.predicate_name
    at, served = name(AT) or AT, name(SERVED) or SERVED
    not_free = {atom.args[0] for atom in problem.init if atom.predicate == (name(NOT_FREE) or NOT_FREE)}
    holders = {atom.args[0] for atom in problem.init if atom.predicate == (name(TOOL_HOLDER) or TOOL_HOLDER)}
    workspaces = {atom.args[0] for atom in problem.init if atom.predicate == (name(WORKSPACE) or WORKSPACE)}
    here = {atom.args[1] for atom in problem.init if atom.predicate == at and atom.args[:1] == (fit.obj,)}
    wanted = {lit.atom.args[1] for lit in problem.goal if lit.positive and lit.atom.predicate in (at, served)
              and len(lit.atom.args) == 2 and lit.atom.args[0] != fit.obj}
    too_small = {fit.location}
    for feedback in earlier:
        before = read_fit(feedback)
        if before is not None and problem.object_name(before.obj) == fit.obj:
            too_small.add(problem.object_name(before.location) or before.location)
    skipped: list[str] = []
    locations = problem.objects_of_type(domain, "location")
    ordered = [loc for loc in locations if loc not in workspaces] + [loc for loc in locations if loc in workspaces]
    for loc in ordered:
        why = None
        if loc in too_small:
            why = f"the {fit.obj} does not fit it"
        elif family is not None and family_of(loc) != family:
            why = f"the instruction asks for a {family}"
        elif loc in named:
            why = "named by the instruction"
        elif loc in holders:
            why = "a tool holder"
        elif loc in here:
            why = f"the {fit.obj} is already there"
        elif loc in not_free:
            why = "not free"
        elif loc in wanted:
            why = "another goal needs it"
        if why is None:
            return loc, skipped
        skipped.append(f"{loc}: {why}")
    return None, skipped
