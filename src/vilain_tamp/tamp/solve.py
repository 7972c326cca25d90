"""Sequence-before-satisfy TAMP: Fast Downward finds a skeleton, the task constructor satisfies it.

`solve` is the paper's TAMP(P): validate the problem, plan symbolically, ground the plan in the
scene and plan every action's motions; on any failure the result carries structured
feedback. `realise_plan` is the motion half alone (the VLM-as-a-planner baseline uses it).
"""

from __future__ import annotations

import time
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import Any, Hashable, Mapping, Sequence

from vilain_tamp.contract.budgets import MAX_QUERIES, MAX_STAGE_ATTEMPTS, WALL_CLOCK_LIMIT_S
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.contract.stats import ActionStats, Stats
from vilain_tamp.motion.actions import build_plan
from vilain_tamp.motion.containers import ActionContainer, Checkpoint, StepRef, Task
from vilain_tamp.motion.core import InterfaceState, Segment
from vilain_tamp.motion.feedback import motion_feedback, validation_feedback, with_perceived
from vilain_tamp.motion.placement import judge_resting
from vilain_tamp.motion.planning import MotionResult, plan_stages
from vilain_tamp.motion.search_rules import state_signature
from vilain_tamp.motion.skills import known_skill
from vilain_tamp.motion.validation import replay_solution
from vilain_tamp.motion.world_view import MAX_TRAVEL, MotionWorld
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.symbolic.planner import DEFAULT_SEARCH, plan as plan_symbolically
from vilain_tamp.symbolic.planner_result import PlannerResult
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.tamp.end_state import goal_violations
from vilain_tamp.tamp.task_feedback import task_planner_feedback, undeclared_skill_feedback, unknown_objects_feedback
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState, initial_state


@dataclass(frozen=True)
class TampBudget:
    """Limits of one TAMP call.

    The motion search is decided by counted work: `max_stage_attempts` stage attempts and
    `motion_queries` collision queries (each RRT-Connect search at most contract/budgets.py
    `RRT_MAX_CHECKS` validity checks of them), so its answer does not depend on the machine's
    speed or load; `motion_time_s` is only its outer wall-clock safety limit (hitting it is
    reported as stop reason "wall_clock_limit"). Fast Downward has no counted bound on its
    search (symbolic/planner.py): `task_time_limit_s` is its CPU-time limit.
    """

    task_time_limit_s: float = 20.0
    task_memory_limit_mb: int = 2048
    motion_time_s: float = WALL_CLOCK_LIMIT_S
    max_stage_attempts: int = MAX_STAGE_ATTEMPTS
    seed: int = 0
    search: str = DEFAULT_SEARCH
    motion_queries: int = MAX_QUERIES


@dataclass(frozen=True)
class TampResult:
    """A verified plan with its trajectories, or the feedback explaining why there is none."""

    success: bool
    plan: tuple[PlanStep, ...]
    trajectories: tuple[Segment, ...]
    feedback: Feedback | None
    stats: Stats = field(default_factory=Stats)

    def __post_init__(self) -> None:
        object.__setattr__(self, "plan", tuple(self.plan))
        object.__setattr__(self, "trajectories", tuple(self.trajectories))

    def to_dict(self, with_trajectories: bool = False) -> dict[str, Any]:
        return result_dict(self.success, self.plan, self.trajectories, self.feedback, self.stats, with_trajectories)


def result_dict(success: bool, plan: Sequence[PlanStep], trajectories: Sequence[Segment], feedback: Feedback | None,
                stats: Stats, with_trajectories: bool = False) -> dict[str, Any]:
    """A TAMP result's JSON form (`vilain-tamp tamp --json`; trajectories only if asked)."""
    data: dict[str, Any] = {
        "success": success,
        "plan": [str(step) for step in plan],
        "feedback": feedback.to_dict() if feedback else None,
        "stats": stats.to_dict(),
    }
    if with_trajectories:
        data["trajectories"] = [segment.to_dict() for segment in trajectories]
    return data


class KitchenCache:
    """Compiled models per scene, so repeated TAMP calls on one scene compile it once.

    `max_travel` (m) is the validation resolution of the worlds it makes (motion/world_view.py).
    """

    def __init__(self, max_travel: float = MAX_TRAVEL) -> None:
        self._worlds: dict[int, tuple[Scene, MotionWorld]] = {}
        self.max_travel = max_travel

    def world(self, scene: Scene) -> MotionWorld:
        key = id(scene)
        hit = self._worlds.get(key)
        if hit is None or hit[0] is not scene:
            hit = (scene, MotionWorld(build_model(scene), max_travel=self.max_travel))
            self._worlds[key] = hit
        return hit[1]




class PrefixStore:
    """Where earlier motion searches first reached each action of their plans (`Checkpoint`s), so
    that a corrective round whose plan keeps the first k actions resumes there (one store an
    episode: pipeline/run.py; `solve` and `realise_plan` resume only when given one, so a call
    timed or repeated on its own searches the whole plan).

    A checkpoint depends on nothing but the world, the start state, the budget (its counts and
    seed) and the steps before it: the search until then is the same for every plan with that
    prefix (the transits are not planned yet, and nothing but RRT-Connect draws random numbers),
    and the checkpoint holds the counted work spent by then. So a plan resumed from one searches
    exactly as the whole plan would, and gives the same answer, as long as the search stays after
    the prefix. When it would have to choose again in the prefix (every way on from its first
    outcome fails, or a transit of the prefix finds no path), the whole plan is searched from the
    start instead: the answer is again the same, at the cost of the resumed part done twice.
    The newest `size` prefixes are kept.
    """

    def __init__(self, size: int = 64) -> None:
        self.size = size
        self._entries: OrderedDict[Hashable, tuple[MotionWorld, Checkpoint]] = OrderedDict()

    @staticmethod
    def _key(world: MotionWorld, start: WorldState, budget: TampBudget, steps: Sequence[StepRef]) -> Hashable:
        return id(world), state_signature(InterfaceState(start)), budget, tuple((s.action, s.args) for s in steps)

    def remember(self, world: MotionWorld, start: WorldState, budget: TampBudget, steps: Sequence[StepRef],
                 checkpoints: Mapping[int, Checkpoint]) -> None:
        """Keep a search's checkpoints (`Task.checkpoints`) under the steps before each."""
        for index, checkpoint in checkpoints.items():
            key = self._key(world, start, budget, steps[:index])
            self._entries[key] = (world, checkpoint)
            self._entries.move_to_end(key)
        while len(self._entries) > self.size:
            self._entries.popitem(last=False)

    def longest(self, world: MotionWorld, start: WorldState, budget: TampBudget,
                steps: Sequence[StepRef]) -> Checkpoint | None:
        """The checkpoint of the longest proper prefix of `steps` searched before, if any."""
        for index in range(len(steps) - 1, 0, -1):
            hit = self._entries.get(self._key(world, start, budget, steps[:index]))
            if hit is not None and hit[0] is world:
                return hit[1]
        return None


_DEFAULT_CACHE = KitchenCache()


def solve(
    domain: Domain,
    problem: Problem | str,
    scene: Scene,
    budget: TampBudget = TampBudget(),
    *,
    start: WorldState | None = None,
    cache: KitchenCache | None = None,
    perceived: Mapping[str, str] | None = None,
    prefixes: PrefixStore | None = None,
) -> TampResult:
    """TAMP(P): symbolic plan, then motions for it; feedback from whichever level failed.

    `perceived` (name -> "the apple was perceived at ...") is said in motion feedback when the
    scene's poses came from perception (perception/perceived_scene.py); `prefixes`, the checkpoints of
    the episode's earlier rounds, let the motion search resume an unchanged prefix (`PrefixStore`)."""
    began = time.perf_counter()
    planned = plan_symbolically(domain, problem, time_limit_s=budget.task_time_limit_s,
                                memory_limit_mb=budget.task_memory_limit_mb, search=budget.search)
    if not planned.solved:
        stats = _with_task_planning(Stats(), planned, total_s=round(time.perf_counter() - began, 6))
        return TampResult(False, (), (), task_planner_feedback(planned), stats)
    goal = _goal_of(domain, problem)
    result = realise_plan(planned.steps, scene, budget, start=start, cache=cache, goal=goal, prefixes=prefixes)
    return replace(result, feedback=with_perceived(result.feedback, perceived or {}),
                   stats=_with_task_planning(result.stats, planned, total_s=round(time.perf_counter() - began, 6)))


def _with_task_planning(stats: Stats, planned: PlannerResult, total_s: float) -> Stats:
    """`stats` with the task planner's part (one Fast Downward call) and the call's total time."""
    return replace(stats, task_planning_s=round(planned.time_s, 6), tp_attempts=1, planner_status=planned.status,
                   planner_exit_code=planned.exit_code, planner_limit=planned.limit, plan_length=len(planned.steps),
                   total_s=total_s)


def _plan_motion(root: Task, state: WorldState, budget: TampBudget, world: MotionWorld,
                 checkpoint: Checkpoint | None) -> MotionResult:
    return plan_stages(root, InterfaceState(state), wall_clock_limit_s=budget.motion_time_s,
                       max_attempts=budget.max_stage_attempts, max_queries=budget.motion_queries,
                       meter=world.queries, seed=budget.seed, resume=checkpoint)


def _actions(root: Task) -> list[ActionContainer]:
    """The plan's action containers: `build_plan` makes the task of one per step."""
    actions = []
    for child in root.children:
        if not isinstance(child, ActionContainer):
            raise TypeError(f"the plan's task holds a {type(child).__name__}, not an action container")
        actions.append(child)
    return actions


def _goal_of(domain: Domain, problem: Problem | str) -> tuple[Literal, ...]:
    if isinstance(problem, Problem):
        return tuple(problem.goal)
    parsed = parse_problem(problem, domain)
    return tuple(parsed.problem.goal) if parsed.problem is not None else ()


def realise_plan(
    steps: Sequence[PlanStep],
    scene: Scene,
    budget: TampBudget = TampBudget(),
    *,
    start: WorldState | None = None,
    cache: KitchenCache | None = None,
    goal: Sequence[Literal] = (),
    prefixes: PrefixStore | None = None,
) -> TampResult:
    """The motion level for a given symbolic plan: ground it, then plan every action's motions;
    a solution must survive the dense replay and leave the world showing `goal` (tamp/end_state.py).
    With `prefixes`, the search resumes the longest prefix of the plan searched before, and keeps
    this search's checkpoints there (`PrefixStore`: the answer is the same either way)."""
    began = time.perf_counter()
    steps = [PlanStep(s.action.lower(), tuple(a.lower() for a in s.args)) for s in steps]
    refs = [StepRef(i + 1, s.action, s.args) for i, s in enumerate(steps)]
    missing = [(r.index, r.text(), name) for r in refs for name in r.args if not scene.has(name)]
    undeclared = [(r, known_skill(r.action)) for r in refs]
    undeclared = [(r, spec) for r, spec in undeclared if spec is None or len(spec.parameters) != len(r.args)]
    if undeclared:  # a domain action no skill realises (or one declared with other parameters)
        return TampResult(False, tuple(steps), (), undeclared_skill_feedback(undeclared, [r.text() for r in refs]))
    if missing:
        return TampResult(False, tuple(steps), (), unknown_objects_feedback(missing, [r.text() for r in refs]))
    world = (cache or _DEFAULT_CACHE).world(scene)
    state = start if start is not None else initial_state(world.model, scene)
    root = build_plan(refs, world, state)
    checkpoint = prefixes.longest(world, state, budget, refs) if prefixes is not None else None
    motion = _plan_motion(root, state, budget, world, checkpoint)
    if motion.prefix_needed:  # the search must choose again in the prefix: search the whole plan, afresh
        root = build_plan(refs, world, state)
        motion = _plan_motion(root, state, budget, world, None)
    if prefixes is not None:
        prefixes.remember(world, state, budget, refs, root.checkpoints)
    stats = Stats(
        mp_attempts=1, motion_planning_s=round(time.perf_counter() - began, 6), stage_attempts=motion.attempts,
        collision_queries=motion.queries, budget_exhausted=motion.budget_exhausted, stop_reason=motion.stop_reason,
        actions=tuple(ActionStats(a.name, a.step.action, a.calls, len(a.solutions), round(a.time_s, 6))
                      for a in _actions(root)))
    if motion.success and motion.solution is not None:
        segments = tuple(motion.solution.segments)
        replayed = time.perf_counter()
        report = replay_solution(world, state, segments, steps=refs)
        stats = replace(stats, replay_s=round(time.perf_counter() - replayed, 6), replay_checks=report.checks,
                        replay_covered=report.covered, motion_planning_s=round(time.perf_counter() - began, 6))
        violations = list(report.violations)
        if not violations and report.end is not None:
            violations = goal_violations(goal, report.end, root.children[-1].name if root.children else "",
                                         rests=lambda end, location: judge_resting(world, end, location))
        if violations:
            return TampResult(False, tuple(steps), (), validation_feedback(violations, refs), stats)
        return TampResult(True, tuple(steps), segments, None, stats)
    feedback = motion_feedback(root, refs, motion.budget_exhausted, motion.stop_reason, start=state)
    return TampResult(False, tuple(steps), (), feedback, stats)
