"""ViLaIn-REVISE: corrective planning from motion-level feedback (paper IV-C)."""

from __future__ import annotations

import pytest

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History, Proposal
from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
from vilain_tamp.symbolic import Atom, validate_problem


def equip_feedback() -> Feedback:
    """The paper's example: a_bot cannot take the knife from the knife holder."""
    return Feedback(
        source="motion",
        kind="motion_failure",
        summary="Summary of stages with complete failures:\nequip_tool_4 (Pick)\n  -> grasp_equip_tool_4 (SimpleGrasp)\n"
                "    -> compute ik (ComputeIK)\n      Failure comments: no IK solution for a_bot at knife",
        trace=" 1) pick b_bot carrot tray\n 2) place b_bot carrot cutting_board\n 3) fixture b_bot carrot cutting_board\n"
              " 4) equip_tool a_bot knife knife_holder carrot [FAILURE]\n 5) slice a_bot knife carrot cutting_board",
        message="Motion planning has failed.\nMotion failed during the 'equip_tool' action.\n"
                "During motion planning, a_bot failed to equip the knife from the knife_holder.\n"
                "From the motion planner feedback, the reason for the action failure is because a_bot cannot "
                "reach knife: no inverse kinematics solution exists for any candidate pose.",
        failed_step=4,
        failed_action="equip_tool",
        robot="a_bot",
        objects=("knife", "knife_holder", "carrot"),
        reason="no_ik",
    )


def with_fact(problem_text: str, fact: str) -> str:
    return problem_text.replace("  (:init\n", f"  (:init\n    {fact}\n", 1)


@pytest.fixture
def first(openai_server, make_model, observation, knowledge, answers):
    """An interpreter that has written the initial problem of the Slice Food episode."""
    openai_server.push(answers.boxes, answers.init, answers.goal)
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url))
    result = interpreter.initial("Slice the carrot.", observation, knowledge)
    assert result.error is None
    return interpreter, result.problem_text, result.context


def test_a_corrective_round_adds_can_not_reach_from_motion_feedback(openai_server, first, domain):
    interpreter, initial, context = first
    feedback = equip_feedback()
    openai_server.push("```pddl\n" + with_fact(initial, "(CanNotReach a_bot knife knife_holder)") + "```")

    revised = interpreter.revise(context, feedback, History())

    assert revised.error is None
    report = validate_problem(revised.problem_text, domain)
    assert report.valid and Atom("CanNotReach", ("a_bot", "knife", "knife_holder")) in report.problem.init
    prompt = "\n".join(openai_server.chat_requests[-1].texts())
    assert feedback.render() in prompt
    assert initial.strip() in prompt
    assert "Slice the carrot." in prompt  # the task is restated
    assert "(equip_tool ?robot - robot ?tool - tool ?holder - location ?obj - food):" in prompt
    assert [c["purpose"] for c in revised.model_calls] == ["reviser"]


def test_earlier_rounds_are_shown_in_order(openai_server, first):
    interpreter, initial, context = first
    round_one = with_fact(initial, "(CanNotReach a_bot carrot tray)")
    later = Feedback("task_planner", "unsolvable", "", "", "The task planner found no plan: the problem is unsolvable.")
    history = History().appended(Proposal(problem_text=round_one), equip_feedback())
    openai_server.push(with_fact(initial, "(CanNotReach a_bot knife knife_holder)"))

    revised = interpreter.revise(context, later, history)

    assert revised.error is None
    prompt = "\n".join(openai_server.chat_requests[-1].texts())
    first_at, round_at, latest_at = (prompt.index(initial.strip()), prompt.index("Round 1. Feedback:"),
                                     prompt.index("The task planner found no plan"))
    assert first_at < round_at < latest_at
    assert equip_feedback().render() in prompt and "(CanNotReach a_bot carrot tray)" in prompt


def test_an_invalid_revision_is_retried_then_returned_with_an_error(openai_server, first):
    interpreter, initial, context = first
    bad = with_fact(initial, "(CanNotReach a_bot knife)")
    openai_server.push(bad, bad, bad)
    revised = interpreter.revise(context, equip_feedback(), History())
    assert revised.error.startswith("reviser:") and "wrong_arity" in revised.error
    assert revised.problem_text.strip() == bad.strip()  # best effort: the pipeline turns it into feedback
    assert len(revised.model_calls) == 3
    assert "'CanNotReach' takes 3 arguments" in openai_server.chat_requests[-1].messages[-1]["content"]


def test_revise_takes_the_episode_context(make_model, openai_server):
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url))
    with pytest.raises(TypeError, match="context"):
        interpreter.revise("(define (problem p))", equip_feedback(), History())
