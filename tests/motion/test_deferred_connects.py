"""Transits planned after both ends are known (containers.Task, stages.Transit).

The search semantics on plain callables first (a scripted connector stands in for a transit's
planners, so a path can be refused on purpose), then on the real apple kitchen: a pick whose
next action fails at its ends plans no transit, and a solved plan has its paths in place.
"""

from __future__ import annotations

from typing import Iterator

import pytest

from vilain_tamp.contract.failures import Phase
from vilain_tamp.motion import core
from vilain_tamp.motion.actions import build_action, build_plan
from vilain_tamp.motion.containers import ActionContainer, StepRef, Task
from vilain_tamp.motion.core import Connect, FunctionStage, InterfaceState, Outcome, PendingConnect, Segment
from vilain_tamp.motion.feedback import motion_feedback
from vilain_tamp.motion.planning import plan_stages
from vilain_tamp.motion.stages import Transit
from vilain_tamp.motion.validation import replay_solution
from vilain_tamp.world.state import initial_state


class ScriptedTransit(core.Stage):
    """A connector whose path exists unless the state's `goal` is in `blocked`; deferred inside a task."""

    type_name = "ScriptedTransit"

    def __init__(self, name: str, blocked: set[int]) -> None:
        super().__init__(name)
        self.blocked = blocked
        self.planned: list[int] = []

    def _expand(self, state: InterfaceState, ctx: core.SearchContext) -> Iterator[Outcome]:
        if ctx.defer_connects:
            yield Outcome(state, pending=(PendingConnect(Connect(self, state)),))
            return
        found = self.connect(state, ctx)
        if found is not None:
            yield found

    def connect(self, start: InterfaceState, ctx: core.SearchContext) -> Outcome | None:
        goal = start.prop("goal")
        self.planned.append(goal)
        if goal in self.blocked:
            self.fail("no_path", f"no path to goal {goal}", robot="a_bot")
            return None
        return Outcome(start, (Segment(self.path, "transit", "a_bot", comment=f"to {goal}"),), cost=1.0)


def marker(name: str) -> core.Stage:
    """A stage that moves nothing but leaves a segment saying where it was."""
    return FunctionStage(name, lambda stage, state, ctx: iter([Outcome(state, (Segment(stage.path, "scene", None),))]))


def goals(values: list[int]) -> core.Stage:
    def fn(stage: core.Stage, state: InterfaceState, ctx: core.SearchContext) -> Iterator[Outcome]:
        for value in values:
            yield Outcome(state.with_properties(goal=value))
    return FunctionStage("choose goal", fn, type_name="Generator")


def refuse(name: str) -> core.Stage:
    def fn(stage: core.Stage, state: InterfaceState, ctx: core.SearchContext) -> Iterator[Outcome]:
        stage.fail("no_ik", "never reachable", robot="a_bot")
        return iter(())
    return FunctionStage(name, fn, type_name="Check")


def action(index: int, name: str, children: list[core.Stage]) -> ActionContainer:
    return ActionContainer(StepRef(index, name, ("a_bot",)), children, type_name=name.title())


def test_a_transit_is_planned_only_once_the_plan_has_ended():
    transit = ScriptedTransit("move", blocked=set())
    root = Task("plan", [action(1, "reach", [goals([0, 1, 2]), transit]), action(2, "fail", [refuse("check")])])
    result = plan_stages(root, InterfaceState(world=None))
    assert not result.success
    assert transit.planned == []  # every end of action 2 failed: no path was planned towards any of them
    assert len(root.children[1].children[0].failures) == 3


def test_a_transit_without_path_sends_the_search_back_to_its_action_and_keeps_the_order():
    transit = ScriptedTransit("move", blocked={0})
    first = action(1, "reach", [marker("before"), goals([0, 1, 2]), transit, marker("after")])
    second = action(2, "work", [marker("work")])
    result = plan_stages(Task("plan", [first, second]), InterfaceState(world=None))
    assert result.success and result.solution is not None
    assert result.solution.state.prop("goal") == 1 and transit.planned == [0, 1]
    segments = result.solution.segments
    assert [s.stage_path[-1] for s in segments] == ["before", "move", "after", "work"]
    assert [s.step for s in segments] == [1, 1, 1, 2] and not result.solution.pending
    assert segments[1].comment == "to 1"
    (failure,) = transit.failures
    assert failure.kind == "no_path" and failure.stage_path == ("plan", "reach_1", "move")
    # the outcome that needed the missing path is no solution of the action any more
    assert [o.state.prop("goal") for o in first.solutions] == [1]


def test_feedback_names_the_action_whose_transit_found_no_path():
    transit = ScriptedTransit("move", blocked={0, 1})
    transit.phase = Phase.APPROACH
    steps = [StepRef(1, "reach", ("a_bot",)), StepRef(2, "work", ("a_bot",))]
    root = Task("plan", [ActionContainer(steps[0], [goals([0, 1]), transit], type_name="Reach"),
                         ActionContainer(steps[1], [marker("work")], type_name="Work")])
    result = plan_stages(root, InterfaceState(world=None))
    assert not result.success
    feedback = motion_feedback(root, steps)
    assert feedback.failed_step == 1 and feedback.reason == "no_path"
    assert all(f.phase is Phase.APPROACH for f in feedback.failures)
    assert "move (ScriptedTransit)" in feedback.summary


# ====================================================================== the real kitchen
def test_a_pick_whose_next_action_cannot_start_plans_no_transit(world, start):
    pick = build_action(StepRef(1, "pick", ("a_bot", "apple", "tray")), world, start)
    root = Task("plan", [pick, action(2, "fail", [refuse("check")])])
    result = plan_stages(root, InterfaceState(start), seed=0)
    assert not result.success
    transits = [s for s in pick.walk() if isinstance(s, Transit)]
    assert transits and all(s.calls > 0 for s in transits[:1])
    planners = [s for t in transits for s in t.walk() if s is not t and s.children == ()]
    assert planners and all(s.calls == 0 for s in planners)
    grasps = len(root.children[1].children[0].failures)
    assert grasps > 1  # the search tried several grasps, and built no path for any


def test_a_solved_plan_has_every_path_in_place_and_replays_clean(world, start):
    steps = [StepRef(1, "pick", ("a_bot", "apple", "tray")), StepRef(2, "place", ("a_bot", "apple", "plate"))]

    def solve() -> Outcome:
        result = plan_stages(build_plan(steps, world, start), InterfaceState(start), seed=3)
        assert result.success and result.solution is not None and not result.solution.pending
        return result.solution

    solution = solve()
    names = [s.stage_path for s in solution.segments]
    pre_grasp = next(i for i, p in enumerate(names) if "move to pre-grasp" in p)
    approach = next(i for i, p in enumerate(names) if p[-1] == "approach object")
    assert pre_grasp < approach and solution.segments[pre_grasp].waypoints
    assert [s.step for s in solution.segments] == sorted(s.step or 0 for s in solution.segments)
    report = replay_solution(world, initial_state(world.model), list(solution.segments), steps=steps)
    assert report.ok, [v.comment for v in report.violations]
    again = solve()  # the same seed, the same motions
    assert [[q.tolist() for q in s.waypoints] for s in again.segments] == \
        [[q.tolist() for q in s.waypoints] for s in solution.segments]


def test_an_action_out_of_fresh_attempts_ends_the_search_without_asking_for_more_candidates():
    made = []

    def offer(stage, state, ctx):
        for value in range(10):
            made.append(value)
            yield Outcome(state.with_properties(goal=value))

    second = ActionContainer(StepRef(2, "fail", ("a_bot",)), [refuse("check")], type_name="Fail", max_calls=2)
    root = Task("plan", [action(1, "reach", [FunctionStage("offer", offer)]), second])
    result = plan_stages(root, InterfaceState(world=None))
    assert not result.success and result.stop_reason is None  # an ordinary failure, not a budget stop
    assert made == [0, 1, 2] and len(second.children[0].failures) == 2


def _two_actions(culprit: bool) -> Task:
    second = action(2, "fail", [refuse("check")])
    if culprit:
        second.culprit = lambda state, failures: 0  # the failure depends on action 1's choice only
    return Task("plan", [action(1, "reach", [goals([0, 1])]), second])


@pytest.mark.parametrize("culprit", [False, True])
def test_a_resumed_search_that_must_choose_again_in_the_prefix_says_so(culprit):
    searched = _two_actions(culprit)
    plan_stages(searched, InterfaceState(world=None))
    checkpoint = searched.checkpoints[1]
    assert checkpoint.outcome.state.prop("goal") == 0 and checkpoint.attempts > 0
    resumed = _two_actions(culprit)
    result = plan_stages(resumed, InterfaceState(world=None), resume=checkpoint)
    assert result.prefix_needed and not result.success
    assert resumed.children[0].calls == 0 and len(resumed.children[1].children[0].failures) == 1
