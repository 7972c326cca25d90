"""Prompts as the paper describes them (IV-A): every estimator sees the predicate and action
descriptions, and every model call records the templates (name and hash) its prompt came from."""

from __future__ import annotations

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History
from vilain_tamp.interpreter.vilain.estimators.prompting import describe_actions, describe_predicates, template_hash
from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter

FEEDBACK = Feedback("motion", "motion_failure", "", " 4) equip_tool a_bot knife knife_holder carrot [FAILURE]",
                    "Motion planning has failed.\na_bot failed to equip the knife from the knife_holder.")


def test_the_state_and_goal_prompts_carry_predicate_and_action_descriptions(
        openai_server, make_model, observation, knowledge, domain, answers):
    openai_server.push(answers.boxes, answers.init, answers.goal)
    ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    _, init, goal = openai_server.chat_requests
    predicates, actions = describe_predicates(domain, knowledge), describe_actions(domain, knowledge)
    assert "slice" in actions and ":" in actions.splitlines()[0]  # sentences, not bare signatures
    for request in (init, goal):
        text = "\n".join(request.texts())
        assert predicates in text and actions in text


def test_every_call_records_its_templates_and_their_hashes(openai_server, make_model, observation, knowledge, answers):
    hallucinated = answers.init_plain[:-1] + "    (At spoon plate)\n)"  # one retry of the initial state
    openai_server.push(answers.boxes, hallucinated, answers.init, answers.goal)
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url))
    initial = interpreter.initial("Slice the carrot.", observation, knowledge)
    openai_server.push(initial.problem_text)
    revised = interpreter.revise(initial.context, FEEDBACK, History())

    calls = initial.model_calls + revised.model_calls
    names = [list(call["prompt_templates"]) for call in calls]
    assert names == [
        ["object_estimator_system", "object_estimator"],
        ["initial_state_system", "initial_state"],
        ["initial_state_system", "initial_state", "retry"],
        ["goal_system", "goal"],
        ["reviser_system", "reviser"],
    ]
    for call in calls:
        for name, digest in call["prompt_templates"].items():
            assert digest == template_hash(name) and len(digest) == 12


def test_a_changed_template_has_another_hash(monkeypatch):
    from vilain_tamp.interpreter.vilain.estimators import prompting

    before = template_hash("goal")
    prompting.template_hash.cache_clear()
    monkeypatch.setattr(prompting, "load_template", lambda name: "another text {instruction}")
    try:
        assert prompting.template_hash("goal") != before
    finally:
        prompting.template_hash.cache_clear()
