"""The VLM-as-a-planner baseline through the real client and the scripted server."""

from __future__ import annotations

import json

import pytest

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History, Proposal
from vilain_tamp.interpreter.baseline import BaselinePlanner
from vilain_tamp.symbolic import PlanStep, load_example_problem
from vilain_tamp.symbolic.problem import write_problem

GOOD_PLAN = [
    "(pick b_bot carrot tray)",
    "(place b_bot carrot cutting_board)",
    "(fixture b_bot carrot cutting_board)",
    "(equip_tool a_bot knife knife_holder carrot)",
    "(slice a_bot knife carrot cutting_board)",
]


def plan_json(steps) -> str:
    return json.dumps({"plan": list(steps)})


def texts(request) -> str:
    return "\n".join(request.texts())


def test_a_good_json_plan_becomes_plan_steps(openai_server, make_model, observation, knowledge, answers):
    mixed = GOOD_PLAN[:2] + [{"action": "FIXTURE", "args": ["b_bot", "Carrot", "cutting_board"]}] + GOOD_PLAN[3:]
    openai_server.push(answers.boxes, "```json\n" + plan_json(mixed) + "\n```")
    planner = BaselinePlanner(make_model(openai_server.base_url))

    proposal = planner.initial("Slice the carrot.", observation, knowledge)

    assert isinstance(proposal, Proposal) and proposal.error is None and proposal.problem_text is None
    assert [str(step) for step in proposal.plan] == GOOD_PLAN
    assert proposal.plan[2] == PlanStep("fixture", ("b_bot", "carrot", "cutting_board"))
    objects = proposal.context.data["objects"].types
    assert objects["carrot"] == "food" and objects["plate2"] == "location"
    assert [c["purpose"] for c in proposal.model_calls] == ["object_estimator", "baseline_planner"]
    assert proposal.model_time_s == pytest.approx(sum(c["latency_s"] for c in proposal.model_calls))
    detector, planner_request = openai_server.chat_requests
    assert detector.images() and not planner_request.images()  # O, L and D only, as in the paper
    prompt = texts(planner_request)
    assert "Instruction: Slice the carrot." in prompt
    assert "(equip_tool ?robot - robot ?tool - tool ?holder - location ?obj - food): ?robot, with an empty hand" in prompt
    assert "- knife_holder - location: knife_holder is a small dark block" in prompt
    assert planner_request.response_format["json_schema"]["name"] == "plan"


@pytest.mark.parametrize(
    "bad_step, complaint",
    [
        ("(grasp b_bot carrot tray)", "'grasp' is not an action of domain cooking"),
        ("(pick b_bot carrot)", "pick takes 3 arguments"),
        ("(pick b_bot spoon tray)", "'spoon' is not one of the objects"),
        ("(pick carrot b_bot tray)", "'carrot' is a food, but ?robot of pick must be a robot"),
    ],
)
def test_a_step_that_does_not_fit_is_caught_and_retried(openai_server, make_model, observation, knowledge, answers,
                                                         bad_step, complaint):
    openai_server.push(answers.boxes, plan_json([bad_step] + GOOD_PLAN[1:]), plan_json(GOOD_PLAN))
    proposal = BaselinePlanner(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    assert proposal.error is None and [str(s) for s in proposal.plan] == GOOD_PLAN
    retry = openai_server.chat_requests[-1].messages[-1]["content"]
    assert complaint in retry and "step 1" in retry
    assert [c["accepted"] for c in proposal.model_calls] == [True, False, True]


def test_a_plan_that_stays_wrong_becomes_an_error(openai_server, make_model, observation, knowledge, answers):
    prose = "First pick up the carrot, then slice it."
    openai_server.push(answers.boxes, prose, prose, prose)
    proposal = BaselinePlanner(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    assert proposal.plan == () and proposal.error.startswith("baseline_planner:")
    assert "not valid JSON" in proposal.error
    assert len(openai_server.chat_requests) == 4


def test_revise_answers_motion_feedback_with_a_plan(openai_server, make_model, observation, knowledge, answers):
    openai_server.push(answers.boxes, plan_json(GOOD_PLAN))
    planner = BaselinePlanner(make_model(openai_server.base_url))
    first = planner.initial("Slice the carrot.", observation, knowledge)
    feedback = Feedback(
        "motion", "motion_failure", "", " 4) equip_tool a_bot knife knife_holder carrot [FAILURE]",
        "Motion planning has failed.\nDuring motion planning, a_bot failed to equip the knife from the knife_holder.",
        robot="a_bot", objects=("knife", "knife_holder"),
    )
    swapped = [s.replace("b_bot", "X").replace("a_bot", "b_bot").replace("X", "a_bot") for s in GOOD_PLAN]
    openai_server.push(plan_json(swapped))

    revised = planner.revise(first.context, feedback, History())

    assert revised.error is None and str(revised.plan[3]) == "(equip_tool b_bot knife knife_holder carrot)"
    assert revised.context is first.context  # the detected objects are the episode's
    assert [c["purpose"] for c in revised.model_calls] == ["baseline_reviser"]
    prompt = texts(openai_server.chat_requests[-1])
    assert feedback.render() in prompt and "4. (equip_tool a_bot knife knife_holder carrot)" in prompt
    assert "Instruction: Slice the carrot." in prompt

    history = History().appended(revised, feedback)
    openai_server.push(plan_json(swapped))
    planner.revise(first.context, feedback, history)
    assert "Round 1. Feedback:" in texts(openai_server.chat_requests[-1])


def test_revise_needs_a_plan_it_wrote(make_model, openai_server):
    planner = BaselinePlanner(make_model(openai_server.base_url))
    with pytest.raises(TypeError, match=r"initial\(\)"):
        planner.revise([PlanStep("pick", ("a_bot", "carrot", "tray"))], Feedback("motion", "motion_failure", "", "", "m"), History())


def test_examples_and_the_image_when_asked_for(openai_server, make_model, observation, image, knowledge, domain, answers):
    example = load_example_problem("pick_and_place", domain)
    triples = [("Put the apple on the plate.", write_problem(example),
                [PlanStep("pick", ("b_bot", "apple", "tray")), PlanStep("place", ("b_bot", "apple", "plate"))])]
    openai_server.push(answers.boxes, plan_json(GOOD_PLAN))
    planner = BaselinePlanner(make_model(openai_server.base_url), icl_examples=triples, include_image=True)
    assert planner.initial("Slice the carrot.", observation, knowledge).error is None
    request = openai_server.chat_requests[-1]
    assert request.images() == [image]
    prompt = texts(request)
    assert "Instruction: Put the apple on the plate." in prompt
    assert '"(place b_bot apple plate)"' in prompt
