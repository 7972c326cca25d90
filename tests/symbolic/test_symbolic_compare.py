"""Comparing a generated problem with its ground truth."""

from __future__ import annotations

import pytest

from vilain_tamp.symbolic import Atom, Domain, Literal, PlanStep, Problem, compare_problems
from vilain_tamp.symbolic.compare import score_sets

PAPER_TRACE = [
    PlanStep("pick", ("b_bot", "cucumber", "tray")),
    PlanStep("place", ("b_bot", "cucumber", "cutting_board")),
    PlanStep("fixture", ("b_bot", "cucumber", "cutting_board")),
    PlanStep("equip_tool", ("a_bot", "knife", "knife_holder", "cucumber")),
    PlanStep("slice", ("a_bot", "knife", "cucumber", "cutting_board")),
    PlanStep("clean_up", ("b_bot", "cucumber")),
    PlanStep("serve_food", ("b_bot", "cucumber", "cutting_board", "bowl")),
]
REACH = Atom("CanNotReach", ("a_bot", "knife", "knife_holder"))


def test_a_problem_matches_itself(slice_problem: Problem) -> None:
    comparison = compare_problems(slice_problem, slice_problem)
    for score in (comparison.objects, comparison.init, comparison.goal):
        assert (score.precision, score.recall, score.f1) == (1.0, 1.0, 1.0)
        assert score.missing == [] and score.extra == []
    assert comparison.exact and comparison.plan_solves_ground_truth is None


def test_scores_count_missing_and_extra_facts(slice_problem: Problem) -> None:
    generated = slice_problem.with_init_removed([REACH]).with_objects({"spoon": "tool"})
    generated = generated.with_goal([Literal(Atom("isSliced", ("cucumber",)))])
    comparison = compare_problems(generated, slice_problem)
    assert comparison.init.precision == 1.0 and comparison.init.recall == pytest.approx(8 / 9)
    assert comparison.init.f1 == pytest.approx(16 / 17)
    assert comparison.init.missing == ["(CanNotReach a_bot knife knife_holder)"]
    assert comparison.objects.extra == ["spoon"] and comparison.objects.recall == 1.0
    assert comparison.objects.precision == pytest.approx(9 / 10)
    assert comparison.goal.recall == 0.5 and comparison.goal.precision == 1.0
    assert comparison.goal.missing == ["(Served cucumber bowl)"]
    assert not comparison.exact


def test_names_compare_case_insensitively(slice_problem: Problem) -> None:
    shouted = Problem(
        slice_problem.name,
        "cooking",
        {name.upper(): kind for name, kind in slice_problem.objects.items()},
        {Atom(atom.predicate, tuple(arg.upper() for arg in atom.args)) for atom in slice_problem.init},
        slice_problem.goal,
    )
    assert compare_problems(shouted, slice_problem).exact


def test_type_disagreements_are_listed(slice_problem: Problem) -> None:
    generated = slice_problem.with_objects({"knife": "item"})
    comparison = compare_problems(generated, slice_problem)
    assert comparison.object_type_mismatches == ["knife: item (ground truth: tool)"]
    assert comparison.objects.exact and not comparison.exact


def test_a_plan_for_a_wrong_problem_fails_on_the_ground_truth(domain: Domain, slice_problem: Problem) -> None:
    """Without the CanNotReach fact a_bot may slice; the ground truth says it cannot reach the knife."""
    generated = slice_problem.with_init_removed([REACH])
    own = compare_problems(generated, generated, PAPER_TRACE, domain)
    assert own.plan_solves_ground_truth is True
    comparison = compare_problems(generated, slice_problem, PAPER_TRACE, domain)
    assert comparison.plan_solves_ground_truth is False
    validation = comparison.ground_truth_validation
    assert validation is not None and validation.failed_step == 3
    assert comparison.to_dict()["ground_truth_validation"]["unmet"] == ["(not (CanNotReach a_bot knife knife_holder))"]


def test_empty_sets_score_by_convention() -> None:
    assert score_sets([], [], key=str).f1 == 1.0
    nothing = score_sets([], ["a"], key=str)
    assert (nothing.precision, nothing.recall, nothing.f1) == (1.0, 0.0, 0.0)
    spurious = score_sets(["a"], [], key=str)
    assert (spurious.precision, spurious.recall, spurious.f1) == (0.0, 1.0, 0.0)
