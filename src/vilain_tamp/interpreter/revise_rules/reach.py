"""Motion failure -> the `CanNotReach` fact of the failed phase, so the planner chooses another arm.

A fact that is already there (the same failure again) or was withdrawn as making the problem
unsolvable is skipped for the next candidate. A collision is described in the note by what was
hit: the other arm (an arm–arm collision, both links named) or the wall of a location (the
`<location>_wall` body: a reach or placement failure at that location, which for serve_food
decides whether the source or the destination is blamed).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Iterable, Sequence

from vilain_tamp.interpreter.revise_rules.draft import (
    CAN_NOT_REACH,
    Draft,
    parse_latest,
    replace_problem,
    withdrawn_reach_facts,
)
from vilain_tamp.motion.failures import Failure
from vilain_tamp.motion.feedback import Feedback
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.problem import Problem

__all__ = ["REACH_PAIRS", "REACH_REASONS", "Collision", "add_first_reach_fact", "add_reach_fact", "read_collision",
           "robot_of"]

#: Motion failure kinds that mean "this arm cannot act on that object there".
REACH_REASONS = frozenset({"no_ik", "collision", "cartesian_incomplete", "no_path", "skill_pose_infeasible"})
#: For each action, the (object, location) argument pairs a reach failure can be blamed on, as
#: indices into the step's arguments after the robot, most plausible first.
REACH_PAIRS: dict[str, tuple[tuple[int, int], ...]] = {
    "pick": ((0, 1),),
    "place": ((0, 1),),
    "equip_tool": ((0, 1),),
    "unequip_tool": ((0, 1),),
    "fixture": ((0, 1),),
    "slice": ((1, 2),),
    "clean_up": (),
}
SERVE_GRASP_FIRST = ((0, 1), (0, 2))
SERVE_PLACE_FIRST = ((0, 2), (0, 1))
_GRASP_WORDS = frozenset({"grasp", "pick", "pregrasp", "approach", "lift", "grip", "grab"})
_PLACE_WORDS = frozenset({"place", "release", "lower", "put", "drop", "deposit"})
_WALL_SUFFIX = "_wall"


@dataclass(frozen=True)
class Collision:
    """The first colliding pair of a failure, and what it says about where the arm failed."""

    pair: tuple[str, str]
    arms: tuple[str, str] | None = None  # the robots owning the two bodies, when two arms collide
    wall_of: str | None = None  # the location whose wall (`<location>_wall`) was hit
    wall: str | None = None  # that wall's body name

    def sentence(self) -> str:
        a, b = self.pair
        if self.arms is not None:
            return f"an arm–arm collision, {a} of {self.arms[0]} hit {b} of {self.arms[1]}, the other arm"
        if self.wall is not None:
            other = b if self.wall == a else a
            return f"{other} hit {self.wall}, the wall of the {self.wall_of}"
        return f"a collision between {a} and {b}"


def read_collision(feedback: Feedback, problem: Problem, domain: Domain) -> Collision | None:
    """The collision the feedback chose as its reason (else the first failure's), read against the problem."""
    pair = feedback.collision
    if pair is None:
        pair = next((f.collisions[0] for f in feedback.failures if f.kind == "collision" and f.collisions), None)
    if pair is None or len(pair) != 2:
        return None
    a, b = str(pair[0]), str(pair[1])
    robots = sorted(problem.objects_of_type(domain, "robot"), key=len, reverse=True)

    def owner(body: str) -> str | None:
        return next((robot for robot in robots if body.lower().startswith(robot.lower() + "_")), None)

    owner_a, owner_b = owner(a), owner(b)
    if owner_a and owner_b and owner_a != owner_b:
        return Collision((a, b), arms=(owner_a, owner_b))
    for body in (a, b):
        if body.lower().endswith(_WALL_SUFFIX):
            location = problem.object_name(body[: -len(_WALL_SUFFIX)])
            if location is not None and domain.is_subtype(problem.objects[location], "location"):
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
    collision = read_collision(feedback, problem, domain) if feedback.reason == "collision" else None
    args = tuple(problem.object_name(arg) or arg for arg in feedback.objects)
    pairs, why = _candidate_pairs(action, feedback, args, collision.wall_of if collision else None)
    if why:
        draft.notes.append(why)
    if not pairs:
        if action == "clean_up":
            draft.notes.append(
                f"clean_up by {robot} failed ({feedback.reason}); clean_up acts at no location, so no CanNotReach "
                "fact can express it; nothing is added"
            )
        elif action not in REACH_PAIRS:
            draft.notes.append(f"the rules reviser knows no reach fact for action '{action}'; nothing is added")
        return
    if collision is not None and collision.wall_of is not None:
        locations = {args[loc] for _, loc in pairs if loc < len(args)}
        if collision.wall_of not in locations:
            draft.notes.append(
                f"the wall hit belongs to the {collision.wall_of}, where {action} does not act; the step's own "
                "location is blamed"
            )
    named: list[tuple[str, str]] = []
    for obj_index, loc_index in pairs:
        if max(obj_index, loc_index) >= len(args):
            draft.notes.append(
                f"the feedback gives {len(args)} argument(s) after the robot for {action} ({', '.join(args) or 'none'}); "
                "too few to name the object and location"
            )
            continue
        obj, loc = args[obj_index], args[loc_index]
        if obj not in problem.objects or loc not in problem.objects:
            draft.notes.append(f"({CAN_NOT_REACH} {robot} {obj} {loc}) names an object the problem does not declare; "
                               "skipped")
            continue
        named.append((obj, loc))
    detail = f": {collision.sentence()}" if collision is not None else ""
    for obj, loc in named:
        because = (f"{action} by {robot} failed at {where} ({feedback.reason}{detail}), so {robot} is taken not to "
                   f"reach {obj} at {loc} and the planner must use another arm or another way")
        if add_first_reach_fact(draft, problem, chain, domain, robot, [(obj, loc)], because) is not None:
            return
    draft.notes.append(
        f"every CanNotReach fact that could explain the failure of {action} by {robot} is already in the problem "
        "or was withdrawn; nothing is added"
    )


def _candidate_pairs(action: str | None, feedback: Feedback, args: Sequence[str],
                     wall_of: str | None) -> tuple[tuple[tuple[int, int], ...], str | None]:
    if action != "serve_food":
        return REACH_PAIRS.get(action or "", ()), None
    if wall_of is not None:
        hit = tuple(pair for pair in SERVE_PLACE_FIRST if pair[1] < len(args) and args[pair[1]] == wall_of)
        if hit:
            rest = tuple(pair for pair in SERVE_PLACE_FIRST if pair not in hit)
            return hit + rest, f"serve_food hit the wall of the {wall_of}: blaming the {wall_of} first"
    phase, stage = _failed_phase(feedback.failures, action, feedback.failed_step)
    if phase == "grasp":
        return SERVE_GRASP_FIRST, f"serve_food failed in its grasping phase (stage '{stage}'): blaming the source first"
    if phase == "place":
        return SERVE_PLACE_FIRST, f"serve_food failed in its placing phase (stage '{stage}'): blaming the destination first"
    return SERVE_PLACE_FIRST, "the failures do not show which phase of serve_food failed; blaming the destination first"


def _words(name: str) -> list[str]:
    """Lower-case words of a stage name or type: 'grasp_serve_food_7' and 'SimpleGrasp' alike."""
    spaced = re.sub(r"([a-z0-9])([A-Z])", r"\1 \2", name)
    return [word for word in re.split(r"[^A-Za-z0-9]+", spaced.lower()) if word]


def _stage_phase(name: str) -> str | None:
    for word in _words(name):
        if word in _GRASP_WORDS:
            return "grasp"
        if word in _PLACE_WORDS:
            return "place"
    return None


def _failed_phase(failures: Iterable[Failure], action: str, step: int | None) -> tuple[str | None, str | None]:
    """'place' if any failure lies in a placing sub-stage (the search got past grasping), else 'grasp' if one lies
    in a grasping sub-stage, else None; with the stage name that showed it."""
    container = f"{action}_{step}" if step is not None else None
    seen: dict[str, str] = {}
    for failure in failures:
        phase = None
        for name in failure.stage_path:
            if name == container or name == action:
                continue
            phase = _stage_phase(name)
            if phase:
                seen.setdefault(phase, name)
                break
        if phase is None and failure.stage_type and _stage_phase(failure.stage_type):
            seen.setdefault(_stage_phase(failure.stage_type), failure.stage_type)  # type: ignore[arg-type]
    for phase in ("place", "grasp"):
        if phase in seen:
            return phase, seen[phase]
    return None, None
