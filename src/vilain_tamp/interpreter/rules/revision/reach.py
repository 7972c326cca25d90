"""Motion failure -> the `CanNotReach` fact of the failed phase, so the planner chooses another arm.

A fact that is already there (the same failure again) or was withdrawn as making the problem
unsolvable is skipped for the next candidate. A collision is described in the note by what was
hit: the other arm (an arm–arm collision, both links named) or the wall of a location (a reach
or placement failure at that location, which for serve_food decides whether the source or the
destination is blamed). What the colliding bodies are comes with the feedback in symbols
(`Feedback.parts`, `Failure.parts`), and which part of the action failed as each failure's
`phase`: the reviser reads neither a body's nor a stage's name.

Two failures get a rule of their own:

- a `fixture` or `slice` that collides with the other arm (or the tool the slicing arm holds
  hits the other arm) swaps the arms' roles. `CanNotReach` of the food at the workspace would
  forbid that arm to fixture *and* to slice, which leaves no arm for the other role, so the arm
  that cut (the slice's, or the one the fixture ran into) loses the tools instead
  (`CanNotReach <cutter> <tool> <holder>`): the other arm must cut, and the cutter holds the
  food. When the problem already says the other arm cannot take a tool, no swap exists and
  nothing is added (the hold and the cut are the motion planner's choices, which no fact can
  change);
- a transit that found no path (`no_path`) blames the arm that moved, for the step's object
  and location, and the note says what its straight paths hit.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Sequence

from vilain_tamp.contract.failures import Failure, FailureKind, Part, Phase
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.contract.skills import Pairs, Role
from vilain_tamp.interpreter.rules.revision.draft import (
    CAN_NOT_REACH,
    Draft,
    parse_latest,
    replace_problem,
    withdrawn_reach_facts,
)
from vilain_tamp.motion.skills import known_skill
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem.value import Problem

__all__ = ["REACH_REASONS", "Collision", "add_first_reach_fact", "add_reach_fact", "reach_pairs", "read_collision",
           "robot_of"]

#: Motion failure kinds that mean "this arm cannot act on that object there".
REACH_REASONS = frozenset({FailureKind.NO_IK, FailureKind.COLLISION, FailureKind.CARTESIAN_INCOMPLETE,
                           FailureKind.NO_PATH, FailureKind.SKILL_POSE_INFEASIBLE})
#: Failure kinds whose collision pairs say what was hit (a no_path's pairs are its straight tries').
_HIT_REASONS = frozenset({FailureKind.COLLISION, FailureKind.SKILL_POSE_INFEASIBLE, FailureKind.CARTESIAN_INCOMPLETE})
AT, TOOL_HOLDER = "At", "ToolHolder"



def reach_pairs(action: str | None, phase: Phase | None = None) -> Pairs | None:
    """The (object, location) argument pairs (indices into the step's arguments, the robot being 0)
    a reach failure of `action` in `phase` implicates, most plausible first, as its skill declares
    them (`SkillDeclaration.implicated_in`); None for an action no skill declares."""
    spec = known_skill(action or "")
    return spec.implicated_in(phase) if spec is not None else None


def _role(action: str | None) -> Role | None:
    """The action's part in a two-arm skill (`Role`; motion/cooking_skills.py)."""
    spec = known_skill(action or "")
    return spec.role if spec is not None else None


def _held_tool(action: str | None, step: Sequence[str]) -> dict[str, str] | None:
    """The tool the acting arm holds during the step (a cut's tool), as {tool: robot}; `step` is
    the step's arguments, the robot first."""
    spec = known_skill(action or "")
    if spec is None or spec.cuts is None or spec.cuts[0] >= len(step):
        return None
    return {step[spec.cuts[0]]: step[0]}


@dataclass(frozen=True)
class Collision:
    """The first colliding pair of a failure, and what it says about where the arm failed."""

    pair: tuple[str, str]
    arms: tuple[str, str] | None = None  # the robots owning the two bodies, when two arms collide
    wall_of: str | None = None  # the location whose wall was hit
    wall: str | None = None  # that wall's body name
    held: frozenset[str] = frozenset()  # bodies of the pair that are objects an arm holds (the knife)

    def sentence(self) -> str:
        a, b = self.pair
        if self.arms is not None:
            first = f"{a} held by {self.arms[0]}" if a in self.held else f"{a} of {self.arms[0]}"
            second = f"{b} held by {self.arms[1]}" if b in self.held else f"{b} of {self.arms[1]}"
            return f"an arm–arm collision, {first} hit {second}, the other arm"
        if self.wall is not None:
            other = b if self.wall == a else a
            return f"{other} hit {self.wall}, the wall of the {self.wall_of}"
        return f"a collision between {a} and {b}"

    def other_arm(self, robot: str) -> str | None:
        """The arm `robot` collided with, if this is a collision between the two arms."""
        if self.arms is None or robot not in self.arms:
            return None
        return self.arms[1] if self.arms[0] == robot else self.arms[0]


def read_collision(feedback: Feedback, problem: Problem, domain: Domain,
                   held: dict[str, str] | None = None) -> Collision | None:
    """The collision the feedback chose as its reason (else the first failure's), read against the problem.

    `held` maps objects an arm holds during the failed step (the slicing arm's knife) to that
    arm, so that the knife hitting the other arm reads as the two arms colliding.
    """
    pair, parts = feedback.collision, feedback.parts
    if pair is None:
        first = next((f for f in feedback.failures if f.kind is FailureKind.COLLISION and f.collisions), None)
        pair, parts = (first.collisions[0], first.parts) if first is not None else (None, None)
    if pair is None or len(pair) != 2:
        return None
    a, b = str(pair[0]), str(pair[1])
    if parts is None:  # a record from before feedback named its bodies in symbols: nothing is known of them
        return Collision((a, b))
    holding = dict(held or {})

    def declared(name: str | None, kind: str) -> str | None:
        found = problem.object_name(name) if name else None
        return found if found is not None and domain.is_subtype(problem.objects[found], kind) else None

    def held_item(part: Part) -> str | None:
        item = problem.object_name(part.item) if part.item else None
        return item if item in holding else None

    owners = [holding[item] if (item := held_item(part)) else declared(part.robot, "robot") for part in parts]
    if owners[0] and owners[1] and owners[0] != owners[1]:
        return Collision((a, b), arms=(owners[0], owners[1]),
                         held=frozenset(body for body, part in zip((a, b), parts) if held_item(part)))
    for body, part in zip((a, b), parts):
        location = declared(part.location, "location") if part.wall else None
        if location is not None:
            return Collision((a, b), wall_of=location, wall=body)
    return Collision((a, b))


def robot_of(feedback: Feedback, problem: Problem, domain: Domain) -> str | None:
    """The acting arm: the feedback's robot, else the robot of its failures, if the problem declares it."""
    for candidate in [feedback.robot, *(failure.robot for failure in feedback.failures)]:
        if candidate:
            name = problem.object_name(candidate)
            if name is not None and domain.is_subtype(problem.objects[name], "robot"):
                return name
    return None


def add_reach_facts(draft: Draft, problem: Problem, chain: Sequence[str], domain: Domain,
                    requests: Iterable[tuple[str, Sequence[tuple[str, str]], str]]) -> list[Atom]:
    """`add_first_reach_fact` for each (robot, pairs, because) in turn, each seeing the facts the
    earlier ones added; the facts added (empty: the caller notes that nothing was)."""
    current, added = problem, []
    for robot, pairs, because in requests:
        fact = add_first_reach_fact(draft, current, chain, domain, robot, pairs, because)
        if fact is not None:
            current = current.with_init_added([fact])
            added.append(fact)
    return added


def add_first_reach_fact(draft: Draft, problem: Problem, chain: Sequence[str], domain: Domain, robot: str,
                         pairs: Iterable[tuple[str, str]], because: str) -> Atom | None:
    """Add the first `CanNotReach robot obj loc` of `pairs` that the problem lacks and no revision withdrew.

    Skipped candidates get a note each (a fact already present is the same failure again); the
    caller notes the case where none is left. `because` completes "added <fact>: ...".
    """
    rejected = withdrawn_reach_facts(chain, problem, domain)
    predicate = domain.predicate_name(CAN_NOT_REACH) or CAN_NOT_REACH
    for obj, loc in pairs:
        fact = Atom(predicate, (robot, obj, loc))
        if fact in problem.init:
            draft.notes.append(
                f"{fact} is already in the problem: the same failure repeated; trying the next most plausible fact"
            )
            continue
        if fact in rejected:
            draft.notes.append(
                f"{fact} was withdrawn earlier because the problem became unsolvable with it; not adding it again"
            )
            continue
        replace_problem(draft, problem.with_init_added([fact]))
        draft.added.append(fact)
        draft.notes.append(f"added {fact}: {because}")
        return fact
    return None


def add_reach_fact(draft: Draft, feedback: Feedback, chain: Sequence[str], domain: Domain) -> None:
    """The motion rule: blame the failed phase's (object, location) on the acting arm."""
    problem = parse_latest(draft, domain)
    if problem is None:
        return
    action = domain.action_name(feedback.failed_action or "") or feedback.failed_action
    where = f"step {feedback.failed_step}" if feedback.failed_step is not None else "a step"
    if feedback.reason not in REACH_REASONS:
        draft.notes.append(
            f"motion failed at {where} ({action}) for reason '{feedback.reason}', which is not a reachability "
            "failure; no CanNotReach fact explains it, so nothing is added"
        )
        return
    robot = robot_of(feedback, problem, domain)
    if robot is None:
        draft.notes.append(
            f"motion failed at {where} ({action}), but the feedback names no robot of the problem "
            f"(robot={feedback.robot!r}); nothing is added"
        )
        return
    args = tuple(problem.object_name(arg) or arg for arg in feedback.objects)
    step = (robot, *args)  # the step's arguments as the skill's indices count them
    held = _held_tool(action, step)  # the slicing arm holds the tool
    hit = feedback.reason in _HIT_REASONS and (feedback.reason is FailureKind.COLLISION or feedback.collision is not None)
    collision = read_collision(feedback, problem, domain, held) if hit else None
    other = collision.other_arm(robot) if collision is not None else None
    if action is not None and collision is not None and other is not None and _role(action) is not None:
        _swap_roles(draft, feedback, problem, chain, domain, action, robot, other, args, collision, where)
        return
    pairs, why = _candidate_pairs(action, feedback, step, collision.wall_of if collision else None)
    if why:
        draft.notes.append(why)
    if not pairs:
        if reach_pairs(action) == ():
            draft.notes.append(
                f"{action} by {robot} failed ({feedback.reason}); {action} acts at no location, so no CanNotReach "
                "fact can express it; nothing is added"
            )
        elif reach_pairs(action) is None:
            draft.notes.append(f"the rules reviser knows no reach fact for action '{action}'; nothing is added")
        return
    if collision is not None and collision.wall_of is not None:
        locations = {step[loc] for _, loc in pairs if loc < len(step)}
        if collision.wall_of not in locations:
            draft.notes.append(
                f"the wall hit belongs to the {collision.wall_of}, where {action} does not act; the step's own "
                "location is blamed"
            )
    named: list[tuple[str, str]] = []
    for obj_index, loc_index in pairs:
        if max(obj_index, loc_index) >= len(step):
            draft.notes.append(
                f"the feedback gives {len(args)} argument(s) after the robot for {action} ({', '.join(args) or 'none'}); "
                "too few to name the object and location"
            )
            continue
        obj, loc = step[obj_index], step[loc_index]
        if obj not in problem.objects or loc not in problem.objects:
            draft.notes.append(f"({CAN_NOT_REACH} {robot} {obj} {loc}) names an object the problem does not declare; "
                               "skipped")
            continue
        named.append((obj, loc))
    detail = f": {collision.sentence()}" if collision is not None else ""
    if feedback.reason is FailureKind.NO_PATH:
        blocked = f"; its straight paths hit {feedback.collision[1]}" if feedback.collision and len(feedback.collision) == 2 else ""
        detail = f": no collision-free transit of {robot} was found{blocked}"
    for obj, loc in named:
        because = (f"{action} by {robot} failed at {where} ({feedback.reason}{detail}), so {robot} is taken not to "
                   f"reach {obj} at {loc} and the planner must use another arm or another way")
        if add_first_reach_fact(draft, problem, chain, domain, robot, [(obj, loc)], because) is not None:
            return
    draft.notes.append(
        f"every CanNotReach fact that could explain the failure of {action} by {robot} is already in the problem "
        "or was withdrawn; nothing is added"
    )


def _holders_of(problem: Problem, domain: Domain, tool: str) -> list[str]:
    """The tool holders the tool stands in at the start (where an arm would take it from)."""
    at = domain.predicate_name(AT) or AT
    holder = domain.predicate_name(TOOL_HOLDER) or TOOL_HOLDER
    holders = {atom.args[0] for atom in problem.init if atom.predicate == holder and atom.args}
    return sorted(atom.args[1] for atom in problem.init
                  if atom.predicate == at and len(atom.args) == 2 and atom.args[0] == tool and atom.args[1] in holders)


def _tools_in_holders(problem: Problem, domain: Domain) -> list[tuple[str, str]]:
    return [(tool, holder) for tool in problem.objects_of_type(domain, "tool") for holder in _holders_of(problem, domain, tool)]


def _swap_roles(draft: Draft, feedback: Feedback, problem: Problem, chain: Sequence[str], domain: Domain,
                action: str, robot: str, other: str, args: Sequence[str], collision: Collision, where: str) -> None:
    """A fixture or a slice that collided with the other arm: the arms swap roles, if they can.

    The arm that cut (the slice's robot, or the arm the fixture ran into) is kept from the tools
    (`CanNotReach <cutter> <tool> <holder>`), so the other arm must cut and the cutter holds the
    food down. The swap needs the arm that would cut to reach a tool; a `CanNotReach` of the
    problem saying it cannot means there is no other assignment of the arms, and nothing is
    added.
    """
    predicate = domain.predicate_name(CAN_NOT_REACH) or CAN_NOT_REACH
    hit = f"{action} by {robot} failed at {where} ({feedback.reason}: {collision.sentence()})"
    cutting = _role(action) is Role.CUT
    need = 3 if cutting else 2
    if len(args) < need:
        draft.notes.append(f"{hit}; the feedback gives too few arguments for {action} to name the food and the "
                           "workspace; nothing is added")
        return
    food, workspace = (args[1], args[2]) if cutting else (args[0], args[1])
    cutter, holder = (robot, other) if cutting else (other, robot)
    tools = _tools_in_holders(problem, domain)
    if not tools:
        draft.notes.append(f"{hit}; no tool stands in a tool holder in the initial state, so no fact can keep {cutter} "
                           "from cutting; nothing is added")
        return
    if all(Atom(predicate, (holder, tool, place)) in problem.init for tool, place in tools):
        draft.notes.append(
            f"{hit}: the arms would have to swap roles ({holder} slicing, {cutter} holding the {food}), but "
            f"{' and '.join(str(Atom(predicate, (holder, t, h))) for t, h in tools)} says {holder} cannot take "
            f"{'the ' + tools[0][0] if len(tools) == 1 else 'any tool'}, so there is no other assignment of the arms; "
            + ("the hold and the cut are the motion planner's choices, which no fact changes" if cutting
               else "the hold is the motion planner's choice, which no fact changes") + "; nothing is added"
        )
        return
    added = add_reach_facts(draft, problem, chain, domain, [
        (cutter, [(tool, place)], f"{hit}, so the arms swap roles: {cutter} is taken not to take the {tool} from the "
                                  f"{place}, so {holder} slices the {food} and {cutter} holds it down on the {workspace}")
        for tool, place in tools])
    if not added:
        draft.notes.append(
            f"every CanNotReach fact that would keep {cutter} from the tools after the failure of {action} by {robot} is "
            "already in the problem or was withdrawn; nothing is added"
        )


def _candidate_pairs(action: str | None, feedback: Feedback, step: Sequence[str],
                     wall_of: str | None) -> tuple[Pairs, str | None]:
    """The pairs to blame, most plausible first, and a note why (`step`: the robot, then the args)."""
    spec = known_skill(action or "")
    if spec is None or not spec.implicated_by_phase:  # an action that grasps or places, not both
        return reach_pairs(action) or (), None
    default = spec.implicated
    if wall_of is not None:
        hit = tuple(pair for pair in default if pair[1] < len(step) and step[pair[1]] == wall_of)
        if hit:
            rest = tuple(pair for pair in default if pair not in hit)
            return hit + rest, f"{action} hit the wall of the {wall_of}: blaming the {wall_of} first"
    half, failure = _failed_half(feedback.failures)
    where = f" (stage '{'/'.join(failure.stage_path)}')" if failure is not None else ""
    if half is Phase.GRASP:
        return spec.implicated_in(Phase.GRASP), \
            f"{action} failed in its grasping phase{where}: blaming the source first"
    if half is Phase.PLACE:
        return spec.implicated_in(Phase.PLACE), \
            f"{action} failed in its placing phase{where}: blaming the destination first"
    return default, f"the failures do not show which phase of {action} failed; blaming the destination first"


def _failed_half(failures: Iterable[Failure]) -> tuple[Phase | None, Failure | None]:
    """PLACE if any failure lies in the placing half of the action (the search got past grasping),
    else GRASP if one lies in the grasping half, else None (`Phase.half`); with the first failure
    that showed it."""
    seen: dict[Phase, Failure] = {}
    for failure in failures:
        half = failure.phase.half if failure.phase is not None else None
        if half is not None:
            seen.setdefault(half, failure)
    for half in (Phase.PLACE, Phase.GRASP):
        if half in seen:
            return half, seen[half]
    return None, None
