"""When the world changes so that no motion plan exists from the observed state, execution stops
with an execution_failure in the three feedback levels, and the failure goes back to the
corrective loop: a new episode on the world as observed, whose plan then executes (paper V-D)."""

from __future__ import annotations

import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.contract import Feedback
from vilain_tamp.execution.disturb import parse_disturbances
from vilain_tamp.execution.executor import ExecutionSettings, Executor
from vilain_tamp.perception.observed_scene import observed_scene
from vilain_tamp.pipeline.episode import EpisodeSpec
from vilain_tamp.pipeline.execution_loop import correct_after_execution, corrections_left, needs_task_correction
from vilain_tamp.pipeline.methods import MethodSettings, run_with
from vilain_tamp.pipeline.solution import read_solution
from vilain_tamp.tamp.solve import TampBudget

MOVED = ExecutionSettings(seed=0, disturb=parse_disturbances("move_to=cutting_board,move_at=1"))


@pytest.fixture(scope="module")
def moved(pick_place):
    """The apple is put on the cutting board before the pick: the plan's `pick a_bot apple tray` is void."""
    record = pick_place.executor.run(pick_place.result.plan, pick_place.result.trajectories, pick_place.goal, MOVED)
    return pick_place, record


def test_a_world_no_motion_plan_fits_is_an_execution_failure_in_three_levels(moved):
    _, record = moved
    assert not record.success and record.stopped_at == 1 and needs_task_correction(record)
    (replan,) = record.replans
    assert not replan.success and replan.deviations[0].name == "apple"
    feedback = record.feedback
    assert (feedback.source, feedback.kind, feedback.reason) == ("execution", "execution_failure", "replan_failed")
    assert feedback.failed_step == 1 and feedback.failed_action == "pick" and feedback.robot == "a_bot"
    assert "pick_1 (Pick)" in feedback.summary and "the apple is on cutting_board, not on tray" in feedback.summary
    assert " 1) pick a_bot apple tray [FAILURE]" in feedback.trace
    assert "a_bot failed to pick the apple from the tray" in feedback.message
    assert Feedback.from_dict(record.to_dict()["feedback"]) == feedback and "final_belief" not in record.to_dict()
    (failure,) = record.failures  # the motion planner's own feedback from the observed state, typed
    assert failure.replan_feedback == replan.feedback and failure.replan_feedback.source == "motion"
    assert Feedback.from_dict(record.to_dict()["failures"][0]["details"]["feedback"]) == failure.replan_feedback


def test_the_observed_world_becomes_the_scene_of_a_corrective_round_whose_plan_executes(moved):
    planned, record = moved
    problem = load_problem("pick_and_place", 1)
    spec = problem.episode_spec()
    first = run_with(MethodSettings(), spec, max_cp=3, seed=0)
    left = corrections_left(first, 3)
    assert left == 3 - (len(first.attempts) - 1)
    correction = correct_after_execution(spec, MethodSettings(), record, planned.scene, record.final_belief, left,
                                         seed=0, budget=TampBudget(seed=0))
    assert correction.record is not None and correction.record.success, correction.note
    assert correction.record.plan[0] == "(pick a_bot apple cutting_board)"
    assert "as observed after step 1" in correction.record.scene_source
    world = observed_scene(planned.scene, record.final_belief)
    assert world.item("apple").on == "cutting_board"
    solution = read_solution(correction.record.solution)
    again = Executor(world).run(solution.plan, solution.segments, planned.goal, ExecutionSettings(seed=0))
    assert again.success and all(g["holds"] for g in again.goal)


def test_no_round_is_left_when_the_budget_is_spent(moved):
    planned, record = moved
    problem = load_problem("pick_and_place", 1)
    spec = EpisodeSpec(problem.instruction, problem.scene(), task=problem.task, problem_id=problem.number)
    correction = correct_after_execution(spec, MethodSettings(), record, planned.scene, record.final_belief, 0, seed=0)
    assert correction.record is None and "no corrective round is left" in correction.note


def test_run_execute_corrects_at_the_task_level_and_writes_every_round(tmp_path, capsys):
    import json

    from vilain_tamp.cli import main

    code = main(["run", "--task", "pick_and_place", "--problem", "1", "--execute", "--out", str(tmp_path),
                 "--disturb", "move_to=cutting_board,move_at=1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "task-level correction after step 1" in out and " 1) (pick a_bot apple cutting_board)" in out
    rounds = json.loads((tmp_path / "execution.json").read_text())["rounds"]
    assert [r["execution"]["success"] for r in rounds] == [False, True]
    assert rounds[0]["correction"]["record"]["plan"][0] == "(pick a_bot apple cutting_board)"
    assert rounds[0]["execution"]["feedback"]["kind"] == "execution_failure"
    from vilain_tamp.contract.environment_probe import current_environment

    here = current_environment().to_dict()  # every record in execution.json names its environment
    assert [r["execution"]["environment"] for r in rounds] == [here, here]
    assert rounds[0]["correction"]["record"]["environment"] == here
