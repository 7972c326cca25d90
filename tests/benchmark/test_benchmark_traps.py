"""The motion-level traps of the benchmark fail first with their own failure kind, then are corrected."""

import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.pipeline.run import run_episode
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.knowledge import load_knowledge

DOMAIN = load_domain()
KNOWLEDGE = load_knowledge()


def _episode(task: str, number: int, max_cp: int):
    problem = load_problem(task, number)
    spec = problem.episode_spec(domain=DOMAIN)
    return problem, run_episode(RulesInterpreter(DOMAIN, KNOWLEDGE), spec, max_cp=max_cp)


def test_an_arm_parked_over_the_target_is_met_by_the_other_arm_then_avoided():
    problem, record = _episode("pick_and_place", 11, 3)
    assert "other arm parked over the target" in problem.traps
    first = record.attempts[0].feedback
    assert first.reason == "collision"
    a, b = first.collision
    assert {a[:5], b[:5]} == {"a_bot", "b_bot"}  # a link of each arm
    assert record.success and all(step.split()[1] == "b_bot" for step in record.plan)


def test_a_partition_in_one_arms_transit_path_is_a_no_path_then_the_other_arm_goes():
    problem, record = _episode("pick_and_place", 13, 3)
    assert problem.needs_correction == ("no_path",)
    first = record.attempts[0].feedback
    assert first.reason == "no_path" and first.robot == "a_bot"
    assert record.success and all(step.split()[1] == "b_bot" for step in record.plan)


@pytest.mark.parametrize("number", [4, 8])
def test_an_obstacle_too_big_for_the_bowl_goes_elsewhere(number):
    problem, record = _episode("pick_obstacle_single", number, 3)
    assert problem.needs_correction == ("does_not_fit",)
    assert record.attempts[0].feedback.reason == "does_not_fit"
    assert record.success
    assert not any(step.endswith(" bowl)") for step in record.plan)


def test_the_banana_that_fits_no_bowl_is_reported_infeasible_not_retried():
    problem, record = _episode("pick_and_place", 7, 3)
    assert problem.infeasible
    assert not record.success and len(record.attempts) == 1
    assert record.attempts[0].feedback.reason == "does_not_fit"
    assert any("corrective planning stopped: the task cannot be done as instructed" in note
               for note in record.attempts[-1].notes)


def test_the_dataset_listing_marks_the_problems_infeasible_as_posed(capsys):
    from vilain_tamp.cli import main

    assert main(["dataset", "list"]) == 0
    lines = [line for line in capsys.readouterr().out.splitlines() if "[infeasible as posed]" in line]
    assert [line.split()[:2] for line in lines] == [["pick_and_place", "7"], ["slice_and_serve", "11"], ["slice_and_serve", "15"]]
