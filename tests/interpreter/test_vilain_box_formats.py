"""The detector's answer in either form: boxes normalised to 0..1 (the project's) or Qwen2.5-VL's
native `bbox_2d` in pixels of its resized input; `auto` takes either and the call record says which.
Through the real client against the scripted server on 127.0.0.1."""

from __future__ import annotations

import json

import pytest

from tests.support.images import tiny_png
from vilain_tamp.interpreter.vilain.answers.boxes import parse_qwen_boxes, qwen_input_size, read_boxes
from vilain_tamp.interpreter.vilain.answers.text import AnswerError
from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
from vilain_tamp.perception.observation import Observation

PHOTO = (1280, 720)


def test_qwens_input_is_the_image_with_sides_of_multiples_of_28():
    assert qwen_input_size(1920, 1080) == (1932, 1092)
    assert qwen_input_size(1280, 720) == (1288, 728)
    assert qwen_input_size(644, 364) == (644, 364)  # already multiples of 28: unchanged
    assert qwen_input_size(8, 6) == (84, 56)  # raised to the minimum pixel count
    width, height = qwen_input_size(8000, 4500)  # lowered below the maximum
    assert width % 28 == 0 and height % 28 == 0 and width * height <= 16384 * 28 * 28


def test_qwen_pixels_are_normalised_by_the_models_input():
    (box,) = parse_qwen_boxes('[{"bbox_2d": [322, 182, 644, 364], "label": "apple"}]', (1288, 728))
    assert box.label == "apple" and box.box == pytest.approx((0.25, 0.25, 0.5, 0.5))


def test_a_bad_qwen_answer_names_every_bad_entry():
    answer = json.dumps([{"bbox_2d": [0, 0, 2000, 10], "label": "apple"}, {"bbox_2d": [5, 5, 1, 9], "label": "plate"},
                         {"box": [1, 2, 3, 4], "label": "bowl"}])
    with pytest.raises(AnswerError) as caught:
        parse_qwen_boxes(answer, (1288, 728))
    message = str(caught.value)
    assert "entry 1 (apple): bbox_2d [0, 0, 2000, 10] lies outside the 1288 x 728 pixels" in message
    assert "entry 2 (plate): bbox_2d [5, 5, 1, 9] needs xmin < xmax" in message
    assert "entry 3 must be an object with exactly the keys \"label\" and \"bbox_2d\"" in message


def test_auto_reads_either_form_and_says_which():
    qwen, form = read_boxes('[{"bbox_2d": [10, 10, 20, 20], "label": "apple"}]', "auto", (100, 100))
    assert form == "qwen" and qwen[0].box == pytest.approx((0.1, 0.1, 0.2, 0.2))
    normalised, form = read_boxes('{"objects": [{"label": "apple", "box": [0.1, 0.1, 0.2, 0.2]}]}', "auto", (100, 100))
    assert form == "normalised" and normalised[0].box == pytest.approx((0.1, 0.1, 0.2, 0.2))
    with pytest.raises(AnswerError, match="not normalised"):  # pixels without bbox_2d are not Qwen's
        read_boxes('{"objects": [{"label": "apple", "box": [10, 10, 20, 20]}]}', "auto", (100, 100))


def _qwen(entries: dict[str, list[float]]) -> str:
    width, height = qwen_input_size(*PHOTO)
    return "```json\n" + json.dumps([{"bbox_2d": [round(b[0] * width), round(b[1] * height), round(b[2] * width),
                                                  round(b[3] * height)], "label": label}
                                     for label, b in entries.items()]) + "\n```"


@pytest.mark.parametrize("box_format", ["qwen", "auto"])
def test_a_qwen_answer_yields_the_objects(openai_server, make_model, knowledge, answers, box_format):
    image = tiny_png((90, 90, 90), PHOTO)
    detected = _qwen({"carrot": [0.40, 0.30, 0.55, 0.42], "plate": [0.70, 0.60, 0.85, 0.80],
                      "plate2": [0.10, 0.60, 0.25, 0.80], "knife": [0.05, 0.05, 0.15, 0.30]})
    openai_server.push(detected, answers.init, answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url), box_format=box_format).initial(
        "Slice the carrot.", Observation(image_png=image), knowledge)
    assert result.error is None, result.error
    assert "carrot - food" in result.problem_text and "plate2 - location" in result.problem_text
    detector, init, _ = openai_server.chat_requests
    assert detector.images() == [image]
    assert detector.response_format is None  # no schema: it would forbid the bbox_2d form
    asked = "\n".join(detector.texts())
    assert ("bbox_2d" in asked) == (box_format == "qwen")
    assert result.model_calls[0]["answer_format"] == "qwen"
    assert "- plate: [0.100, 0.600, 0.250, 0.799] (the first plate from the left in the image)" in "\n".join(init.texts())
    assert any("boxes read as qwen" in note and "1288 x 728 model input" in note for note in result.notes)


def test_a_normalised_answer_read_under_auto_is_recorded_as_such(openai_server, make_model, observation, knowledge,
                                                                 answers):
    openai_server.push(answers.boxes, answers.init, answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url), box_format="auto").initial(
        "Slice the carrot.", observation, knowledge)
    assert result.error is None
    assert result.model_calls[0]["answer_format"] == "normalised"
    assert [call["answer_format"] for call in result.model_calls[1:]] == [None, None]
