"""A domain action no skill realises (or one declared with other parameters) is reported as
feedback naming it, before any motion is planned (tamp/solve.py, tamp/task_feedback.py)."""

from __future__ import annotations

from pathlib import Path

from vilain_tamp.motion.skill_spec import SkillSpec
from vilain_tamp.motion.skills import SKILLS
from vilain_tamp.symbolic.domain import builtin_domain_path, load_domain
from vilain_tamp.tamp.solve import TampBudget, solve
from vilain_tamp.world.scene.examples import resolve_scene

PROBLEM = """
(define (problem wipe_the_board)
  (:domain cooking_with_wiping)
  (:objects a_bot b_bot - robot  apple - food  tray cutting_board - location)
  (:init (HandEmpty a_bot) (HandEmpty b_bot) (At apple tray) (isNotFree tray) (isWorkspace cutting_board))
  (:goal (and (isWiped cutting_board))))
"""


def _wiping_domain(tmp_path: Path):
    text = Path(builtin_domain_path()).read_text().replace("(define (domain cooking)", "(define (domain cooking_with_wiping)")
    text = text.replace("(isWorkspace ?loc - location))", "(isWorkspace ?loc - location)\n    (isWiped ?loc - location))", 1)
    text = text.rstrip().removesuffix(")") + """
  (:action wipe
    :parameters (?robot - robot ?loc - location)
    :precondition (and (HandEmpty ?robot) (not (isWiped ?loc)))
    :effect (isWiped ?loc)))
"""
    path = tmp_path / "domain.pddl"
    path.write_text(text)
    return load_domain(path)


def test_an_action_without_a_skill_is_named_in_the_feedback(tmp_path):
    domain = _wiping_domain(tmp_path)
    with SKILLS.registered():
        SKILLS.unregister("wipe")
        result = solve(domain, PROBLEM, resolve_scene("pick_place_apple"), TampBudget(motion_time_s=5))
    assert not result.success and result.plan and str(result.plan[0]) == "(wipe a_bot cutting_board)"
    feedback = result.feedback
    assert (feedback.source, feedback.kind, feedback.failed_action) == ("motion", "undeclared_skill", "wipe")
    assert "no skill is declared for the action 'wipe'" in feedback.summary
    assert " 1) wipe a_bot cutting_board [FAILURE]" in feedback.trace
    assert "register_skill" in feedback.message


def test_a_skill_declared_with_other_parameters_than_the_domain_is_named(tmp_path):
    domain = _wiping_domain(tmp_path)
    wrong = SkillSpec("wipe", ("robot",), lambda step, world: [], "wipe")
    with SKILLS.registered(wrong):
        result = solve(domain, PROBLEM, resolve_scene("pick_place_apple"), TampBudget(motion_time_s=5))
    assert not result.success and result.feedback.kind == "undeclared_skill"
    assert "takes 1 arguments (robot), the step has 2" in result.feedback.summary
