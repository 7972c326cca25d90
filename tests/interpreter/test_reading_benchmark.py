"""Every benchmark instruction and paraphrase reads to its problem's ground-truth goal, and the rules
interpreter chooses the arm of "one arm" by what the scene lets each arm reach."""

from __future__ import annotations

import pytest

from vilain_tamp.benchmark.dataset import list_problems, load_problem
from vilain_tamp.interpreter.rules.goal import parse_goal
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.interpreter.rules.phrasing import Setting
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic import load_domain, load_knowledge, validate_problem

KNOWLEDGE = load_knowledge()


@pytest.mark.parametrize("problem", list_problems(), ids=lambda problem: problem.id.replace("/", "-"))
def test_each_wording_of_a_benchmark_problem_reads_to_its_ground_truth(problem) -> None:
    setting = Setting.of_scene(problem.scene(), KNOWLEDGE, problem.robots)
    truth = sorted(str(literal) for literal in problem.ground_truth().goal)
    for text in (problem.instruction, *problem.paraphrases):
        parsed = parse_goal(text, knowledge=KNOWLEDGE, **setting.reading_inputs())
        assert sorted(str(literal) for literal in parsed.literals) == truth, text


def test_one_arm_is_an_arm_that_reaches_what_the_goal_involves() -> None:
    """pick_obstacle_dual 6: the potato goes to plate2, which a_bot cannot reach."""
    domain = load_domain()
    problem = load_problem("pick_obstacle_dual", 6)
    result = RulesInterpreter(domain, KNOWLEDGE).initial("Put the potato on the second plate with one arm.",
                                                         Observation(scene=problem.scene()), KNOWLEDGE)
    robots = [name for name, kind in validate_problem(result.problem_text, domain, cross_check=False).problem
              .objects.items() if kind == "robot"]
    assert robots == ["b_bot"]
    assert any("chose b_bot: it reaches" in note and "a_bot cannot reach the potato at the plate2" in note
               for note in result.notes)
