"""`--prompt-style authors`: ask as the authors' prompts do (one user turn, reasoning asked for
before the answer, the actions as PDDL, the fixed objects' boxes) and read the answer's last
complete PDDL block strictly. Through the real client against the scripted server on 127.0.0.1."""

from __future__ import annotations

import pytest

from tests.support.images import tiny_png
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History
from vilain_tamp.interpreter.vilain.answers.pddl import last_block
from vilain_tamp.interpreter.vilain.answers.text import AnswerError
from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
from vilain_tamp.perception.observation import Observation

FIXED = {"tray": (0.40, 0.60, 0.60, 0.76), "cutting_board": (0.45, 0.52, 0.58, 0.61), "plate": (0.1, 0.1, 0.2, 0.2)}
QWEN = ('[{"bbox_2d": [515, 218, 708, 306], "label": "carrot"}, {"bbox_2d": [901, 437, 1095, 582], "label": "plate"},'
        ' {"bbox_2d": [64, 36, 193, 218], "label": "knife"}]')


def test_the_last_complete_block_is_the_answer():
    text = "A draft: (:init (At carrot plate)).\nOn reflection ; not that\n(:init\n  (At carrot tray) ; here (\n)\nDone."
    assert last_block(text, ":init") == "(:init\n  (At carrot tray) ; here (\n)"
    assert last_block("first (:goal (and (a))) then (:goal (and (b", ":goal") == "(:goal (and (a)))"
    with pytest.raises(AnswerError, match="no \\(:init ...\\) block"):
        last_block("The carrot is on the tray.", ":init")
    with pytest.raises(AnswerError, match="never closed"):
        last_block("(:init (At carrot tray)", ":init")


def test_authors_style_asks_for_reasoning_and_reads_the_last_block(openai_server, make_model, knowledge, answers):
    image = tiny_png((90, 90, 90), (1280, 720))
    init_answer = ("1) The domain is about cooking.\n2) The carrot lies on the tray.\n3) A first try: (:init (At "
                   "carrot plate))\nCorrected:\n```pddl\n" + answers.init_plain + "\n```")
    goal_answer = "The instruction asks to slice the carrot.\n(:goal (and (isSliced carrot)))"
    openai_server.push(QWEN, init_answer, goal_answer)
    vilain = ViLaInInterpreter(make_model(openai_server.base_url), prompt_style="authors", fixed_boxes=FIXED)
    result = vilain.initial("Slice the carrot.", Observation(image_png=image), knowledge)
    assert result.error is None, result.error
    assert "(At carrot tray)" in result.problem_text and "(At carrot plate)" not in result.problem_text
    detector, init, goal = openai_server.chat_requests
    assert result.model_calls[0]["answer_format"] == "qwen"  # the authors' detector answers natively
    for request in (init, goal):
        assert [m["role"] for m in request.messages] == ["user"]  # one user turn, no system message
        text = "\n".join(request.texts())
        assert "step by step" in text and "(:action pick" in text and ":precondition" in text
    init_text = "\n".join(init.texts())
    assert "- tray: [512, 432, 768, 547]" in init_text  # the fixed objects' boxes, in pixels of the image
    assert "- plate: [128, 72" not in init_text  # a box given for a movable object is never shown
    assert "- carrot: [512, 216, 704, 303]" in init_text
    assert set(result.model_calls[1]["prompt_templates"]) == {"initial_state_authors"}


def test_an_answer_without_a_block_is_unusable_and_asked_again(openai_server, make_model, observation, knowledge,
                                                               answers):
    openai_server.push(answers.boxes, "The carrot is on the tray, so it starts there.", "Still thinking.",
                       "Nothing more.", "(:goal (and (isSliced carrot)))")
    result = ViLaInInterpreter(make_model(openai_server.base_url), prompt_style="authors", box_format="normalised",
                               max_answer_retries=2).initial("Slice the carrot.", observation, knowledge)
    assert result.error is not None and "initial-state estimator" in result.error
    rejected = [call for call in result.model_calls if call["purpose"] == "initial_state_estimator"]
    assert len(rejected) == 3 and all("has no (:init ...) block" in call["rejection"] for call in rejected)
    retry = "\n".join(openai_server.chat_requests[2].texts())
    assert "end with one complete (:init ...) block" in retry


def test_the_authors_reviser_reasons_then_writes_the_whole_problem(openai_server, make_model, observation, knowledge,
                                                                  answers, domain):
    openai_server.push(answers.boxes, answers.init, answers.goal)
    vilain = ViLaInInterpreter(make_model(openai_server.base_url), prompt_style="authors", box_format="normalised")
    first = vilain.initial("Slice the carrot.", observation, knowledge)
    revised = first.problem_text.replace("(isSliced carrot)", "(isSliced carrot)\n    (At carrot plate)")
    openai_server.push("1) The failure: the carrot must end on the plate.\n2) The revision:\n" + revised)
    feedback = Feedback("motion", "motion_failure", "", "", "the carrot could not be placed")
    proposal = vilain.revise(first.context, feedback, History())
    assert proposal.error is None, proposal.error
    assert "(At carrot plate)" in proposal.problem_text
    request = openai_server.chat_requests[-1]
    assert [m["role"] for m in request.messages] == ["user"]
    assert "Find the cause of the failure" in "\n".join(request.texts())
