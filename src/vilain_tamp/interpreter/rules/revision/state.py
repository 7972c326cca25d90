"""A step the world contradicts (`state_mismatch`) -> the initial facts corrected, or a reach fact.

The motion level checks each step's arguments against the planning scene before any motion and
reports what the world holds (the failure's `mismatch`: object, expected, actual). Scenes start with empty
grippers and the plan is consistent with the problem, so when a step expects an object where the
initial state put it and the world has it elsewhere, the initial `At` fact is what is wrong:
it is replaced by the world's location (`isNotFree` follows). When another arm holds or
fixtures the object, the acting arm is told it cannot act on it there (`CanNotReach`), so the
planner lets the other arm act. A correction an earlier revision already made or undid is not
made again: the chain would loop.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from vilain_tamp.contract.failures import FailureKind, Phase
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.contract.measures import StateMismatch
from vilain_tamp.interpreter.rules.revision.draft import Draft, drop_objects, parse_latest, parsed, replace_problem
from vilain_tamp.interpreter.rules.revision.reach import (
    add_first_reach_fact,
    reach_pairs,
    robot_of,
)
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem.value import Problem

__all__ = ["Mismatch", "correct_state", "read_mismatch"]

AT, NOT_FREE = "At", "isNotFree"


@dataclass(frozen=True)
class Mismatch:
    """What a step assumed about one object (or arm) and what the world holds instead."""

    obj: str
    expected: str
    actual: str
    comment: str = ""
    record: StateMismatch | None = None  # the record's mismatch, with the locations and the holder as symbols

    @property
    def actual_location(self) -> str | None:
        """Where the world has the object standing (the record's `actual_on`)."""
        return self.record.actual_on if self.record is not None else None

    @property
    def expected_location(self) -> str | None:
        return self.record.expected_on if self.record is not None else None

    @property
    def holder(self) -> tuple[str, str] | None:
        """('held' | 'fixtured', robot) when the world has the object in an arm."""
        record = self.record
        return (record.hold, record.holder) if record is not None and record.hold and record.holder else None

    @property
    def absent(self) -> bool:
        """Whether the world does not have the object at all."""
        return self.record is not None and not self.record.present


def read_mismatch(feedback: Feedback) -> Mismatch | None:
    """The first state_mismatch failure's mismatch, else the feedback's own."""
    for failure in feedback.failures:
        found = failure.mismatch
        if failure.kind is FailureKind.STATE_MISMATCH and found is not None:
            return Mismatch(found.object, found.expected, found.actual, failure.comment, found)
    found = feedback.mismatch
    if found is not None:
        return Mismatch(found.object, found.expected, found.actual, feedback.message, found)
    return None


def correct_state(draft: Draft, feedback: Feedback, chain: Sequence[str], domain: Domain) -> None:
    """The state_mismatch rule (see the module docstring); every outcome, edit or not, is noted."""
    problem = parse_latest(draft, domain)
    if problem is None:
        return
    mismatch = read_mismatch(feedback)
    where = f"step {feedback.failed_step}" if feedback.failed_step is not None else "a step"
    step = " ".join(filter(None, [feedback.failed_action, feedback.robot, *feedback.objects]))
    if mismatch is None:
        draft.notes.append(f"the motion level reports that {where} contradicts the world but not how (no details); "
                           "nothing is changed")
        return
    obj = problem.object_name(mismatch.obj)  # the motion level names objects as the problem does
    said = f"the motion level reports the {mismatch.obj} is {mismatch.actual}, not {mismatch.expected} ({where}: {step})"
    if obj is None:
        draft.notes.append(f"{said}; the problem declares no {mismatch.obj}, so nothing is changed")
        return
    if domain.is_subtype(problem.objects[obj], "robot"):
        draft.notes.append(
            f"{said}; scenes start with empty grippers, so this is not a wrong initial fact, and the rules reviser "
            "has no rule for what an arm holds in the middle of a plan; nothing is changed"
        )
        return
    if mismatch.absent:
        drop_objects(draft, problem, [obj], f"the motion level reports the {obj} is not in the scene ({where})")
        return
    location = mismatch.actual_location
    if location is not None and _wrong_at_facts(problem, domain, obj, location):
        _move(draft, problem, chain, domain, obj, location, mismatch, said)
        return
    holder = mismatch.holder
    if holder is not None:
        _other_arm(draft, problem, chain, domain, feedback, obj, holder, said)
        return
    if location is not None and _at_facts(problem, domain, obj):
        earlier = _earlier_change(chain, domain, obj, set(_at_facts(problem, domain, obj)))
        draft.notes.append(f"{said}; the problem already puts the {obj} on {location} and nowhere else"
                           + (f" ({earlier})" if earlier else "") + ", so no initial fact is wrong; nothing is changed")
        return
    draft.notes.append(f"{said}; the rules reviser has no rule for this contradiction; nothing is changed")


def _at_facts(problem: Problem, domain: Domain, obj: str) -> list[Atom]:
    at = domain.predicate_name(AT) or AT
    return sorted(atom for atom in problem.init if atom.predicate == at and atom.args[:1] == (obj,))


def _wrong_at_facts(problem: Problem, domain: Domain, obj: str, location: str) -> list[Atom]:
    declared = problem.object_name(location) or location
    return [atom for atom in _at_facts(problem, domain, obj) if len(atom.args) == 2 and atom.args[1] != declared]


def _move(draft: Draft, problem: Problem, chain: Sequence[str], domain: Domain, obj: str, location: str,
          mismatch: Mismatch, said: str) -> None:
    """Replace the object's wrong `At` facts by the world's location, keeping `isNotFree` consistent."""
    loc = problem.object_name(location)
    if loc is None or not domain.is_subtype(problem.objects[loc], "location"):
        draft.notes.append(f"{said}; the problem declares no location {location}, so nothing is changed")
        return
    at = domain.predicate_name(AT) or AT
    expected = mismatch.expected_location
    expected = problem.object_name(expected) if expected else None
    if expected is None or Atom(at, (obj, expected)) not in problem.init:
        draft.notes.append(
            f"{said}; the step's expectation ({mismatch.expected}) is not an initial fact of the problem, so the "
            f"{obj} got there by earlier steps of the plan and the initial state is not what is wrong; nothing is "
            "changed"
        )
        return
    wrong = _wrong_at_facts(problem, domain, obj, loc)
    right = Atom(at, (obj, loc))
    loop = _earlier_change(chain, domain, obj, set(wrong) | {right})
    if loop is not None:
        draft.notes.append(
            f"{said}; {loop}, and correcting it again would loop between revisions; nothing is changed"
        )
        return
    not_free = domain.predicate_name(NOT_FREE) or NOT_FREE
    init = set(problem.init) - set(wrong)
    added = [right] if right not in init else []
    init |= set(added)
    freed = [Atom(not_free, (atom.args[1],)) for atom in wrong
             if Atom(not_free, (atom.args[1],)) in init
             and not any(fact.predicate == at and fact.args[1:] == atom.args[1:] for fact in init)]
    init -= set(freed)
    occupied = Atom(not_free, (loc,))
    if occupied not in init:
        init.add(occupied)
        added.append(occupied)
    replace_problem(draft, problem.with_init_removed(wrong + freed).with_init_added(added))
    draft.removed.extend(wrong + freed)
    draft.added.extend(added)
    removed_text = " and ".join(str(atom) for atom in wrong)
    draft.notes.append(
        f"removed {removed_text} and added {right}: the motion level reports the {obj} is on {loc}, "
        f"not {mismatch.expected}, so the initial state had it in the wrong place"
    )
    for atom in freed:
        draft.notes.append(f"removed {atom}: the problem puts nothing else on {atom.args[0]}, which the {obj} "
                           "no longer occupies")
    if occupied in added:
        draft.notes.append(f"added {occupied}: the {obj} occupies {loc}")
    holder = mismatch.holder
    if holder is not None:
        draft.notes.append(
            f"the {obj} is also {holder[0]} by {holder[1]} in the world; the initial state cannot say so (scenes "
            "start with empty grippers), so no fact is added for it"
        )


def _earlier_change(chain: Sequence[str], domain: Domain, obj: str, facts: set[Atom]) -> str | None:
    """How an earlier revision of the chain already added or removed one of these `At` facts, if one did."""
    problems = [parsed(text, domain) for text in chain]
    for index in range(len(problems) - 1):
        before, after = problems[index], problems[index + 1]
        if before is None or after is None:
            continue
        touched = sorted(((before.init ^ after.init) & facts))
        if touched:
            what = ", ".join(f"{'added' if atom in after.init else 'removed'} {atom}" for atom in touched)
            return f"revision {index + 1} already {what} (where the problem puts the {obj})"
    return None


def _other_arm(draft: Draft, problem: Problem, chain: Sequence[str], domain: Domain, feedback: Feedback, obj: str,
               holder: tuple[str, str], said: str) -> None:
    """The object is in another arm: forbid the acting arm that object there, so the planner uses the other."""
    how, by = holder
    robot = robot_of(feedback, problem, domain)
    holding = problem.object_name(by)
    if robot is None:
        draft.notes.append(f"{said}; the feedback names no acting robot of the problem, so no CanNotReach fact can "
                           "be added; nothing is changed")
        return
    if holding == robot:
        draft.notes.append(
            f"{said}; {robot} itself holds it, so forbidding {robot} the {obj} cannot help the planner choose "
            "another arm; nothing is changed"
        )
        return
    action = domain.action_name(feedback.failed_action or "") or feedback.failed_action or ""
    step = [robot, *(problem.object_name(arg) or arg for arg in feedback.objects)]  # indexed as the skill's pairs
    orders = reach_pairs(action, Phase.GRASP) or ()  # the other arm holds it: taking it is what failed
    pairs = [(step[i], step[j]) for i, j in orders
             if max(i, j) < len(step) and step[i] == obj and step[j] in problem.objects
             and domain.is_subtype(problem.objects[step[j]], "location")]
    if not pairs:
        draft.notes.append(f"{said}; the step names no location of the {obj}, so no CanNotReach fact can express it; "
                           "nothing is changed")
        return
    because = (f"the motion level reports the {obj} is {how} by {by} when {robot} would act on it at {pairs[0][1]} "
               f"({feedback.failed_action} at step {feedback.failed_step}); one arm cannot take what the other "
               f"holds, so the planner should let {by} act on the {obj} or free it first")
    if add_first_reach_fact(draft, problem, chain, domain, robot, pairs, because) is None:
        draft.notes.append(
            f"{said}; the CanNotReach fact that would send the planner to the other arm is already in the problem "
            "or was withdrawn, so it cannot help again; nothing is changed"
        )
