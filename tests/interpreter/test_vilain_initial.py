"""ViLaIn-INITIAL through the real openai client against the scripted server on 127.0.0.1."""

from __future__ import annotations

import pytest

from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic import Atom, load_example_problem, validate_problem
from vilain_tamp.symbolic.problem import write_problem


def user_text(request) -> str:
    return "\n".join(request.texts())


def test_a_good_episode_gives_a_valid_problem(openai_server, make_model, observation, image, knowledge, domain, answers):
    openai_server.push(answers.boxes, answers.init, answers.goal)
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url))

    result = interpreter.initial("Slice the carrot.", observation, knowledge)

    assert result.error is None
    report = validate_problem(result.problem_text, domain, cross_check=True)
    assert report.valid, report.render()
    problem = report.problem
    assert problem.objects == {
        "a_bot": "robot", "b_bot": "robot",
        "tray": "location", "cutting_board": "location", "knife_holder": "location",
        "plate": "location", "plate2": "location",
        "carrot": "food", "knife": "tool",
    }
    assert Atom("At", ("carrot", "tray")) in problem.init
    assert [str(literal) for literal in problem.goal] == ["(isSliced carrot)"]
    assert result.problem_text == write_problem(problem)

    detector, init, goal = openai_server.chat_requests
    assert detector.images() == [image] and init.images() == [image]  # the image went to both
    assert goal.images() == []
    assert detector.response_format["type"] == "json_schema"
    assert "carrot: carrot is a long orange vegetable." in user_text(detector)
    # numbered from left to right in the image (the detector listed the right-hand plate first), with its box
    assert "- plate: [0.100, 0.600, 0.250, 0.800] (the first plate from the left in the image)" in user_text(init)
    assert "- plate2: [0.700, 0.600, 0.850, 0.800] (the second plate from the left in the image)" in user_text(init)
    assert "- plate2 - location (the second plate from the left in the image)" in user_text(goal)
    assert "(At carrot tray)" in user_text(goal) and "Slice the carrot." in user_text(goal)
    assert any("removed a duplicate carrot box" in note for note in result.notes)
    assert [call["purpose"] for call in result.model_calls] == [
        "object_estimator", "initial_state_estimator", "goal_estimator"]
    assert all(call["accepted"] and call["prompt_tokens"] > 0 and not call["cached"] for call in result.model_calls)
    assert result.model_time_s == pytest.approx(sum(call["latency_s"] for call in result.model_calls))


def test_the_predicate_descriptions_replace_examples(openai_server, make_model, observation, knowledge, answers):
    openai_server.push(answers.boxes, answers.init, answers.goal)
    ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    _, init, goal = openai_server.chat_requests
    for request in (init, goal):
        text = user_text(request)
        assert "(CanNotReach ?robot - robot ?obj - item ?loc - location): ?robot cannot reach" in text
        assert "Example" not in text


def test_icl_examples_appear_in_the_prompts(openai_server, make_model, observation, knowledge, domain, answers):
    example = load_example_problem("slice_food", domain)
    pairs = [("Slice the carrot that lies on the tray.", write_problem(example))]
    openai_server.push(answers.boxes, answers.init, answers.goal)
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url), icl_examples=pairs)
    assert interpreter.initial("Slice the carrot.", observation, knowledge).error is None
    detector, init, goal = openai_server.chat_requests
    assert "Example 1:" in user_text(init) and "(CanNotReach a_bot knife knife_holder)" in user_text(init)
    assert "Instruction: Slice the carrot that lies on the tray." in user_text(goal)
    assert "(isSliced carrot)" in user_text(goal)
    assert "Example" not in user_text(detector)


def test_a_malformed_pddl_answer_is_retried_then_becomes_an_error(openai_server, make_model, observation, knowledge, answers):
    broken = "(:init (HandEmpty a_bot) (At carrot tray"
    openai_server.push(answers.boxes, broken, broken, broken, answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)

    assert result.error is not None and result.error.startswith("initial-state estimator:")
    assert "unbalanced parentheses" in result.error
    init_calls = [c for c in result.model_calls if c["purpose"] == "initial_state_estimator"]
    assert [c["round"] for c in init_calls] == [1, 2, 3] and not any(c["accepted"] for c in init_calls)
    retry = openai_server.chat_requests[2]
    assert retry.messages[-2] == {"role": "assistant", "content": broken}
    assert "unbalanced parentheses" in retry.messages[-1]["content"]
    # the goal was still estimated, so the best-effort problem is complete apart from the init
    assert "(isSliced carrot)" in result.problem_text and "; best effort" in result.problem_text


def test_a_hallucinated_object_is_caught_and_named_in_the_retry(openai_server, make_model, observation, knowledge, domain, answers):
    hallucinated = answers.init_plain[:-1] + "    (At spoon plate)\n)"
    openai_server.push(answers.boxes, hallucinated, answers.init, answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)

    assert result.error is None
    assert validate_problem(result.problem_text, domain).valid
    retry = openai_server.chat_requests[2].messages[-1]["content"]
    assert "unknown_object" in retry and "'spoon' is not declared" in retry
    assert result.model_calls[1]["rejection"].count("spoon") >= 1


def test_a_goal_with_a_wrong_predicate_is_retried_with_the_suggestion(openai_server, make_model, observation, knowledge, answers):
    openai_server.push(answers.boxes, answers.init, "(:goal (and (Sliced carrot)))", answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)

    assert result.error is None and "(isSliced carrot)" in result.problem_text
    retry = openai_server.chat_requests[3].messages[-1]["content"]
    assert "'Sliced' is not a predicate" in retry and "did you mean 'isSliced'?" in retry


def test_prose_instead_of_json_boxes_is_retried(openai_server, make_model, observation, knowledge, answers):
    prose = "I can see a carrot on the grey tray and two white plates."
    openai_server.push(prose, answers.boxes, answers.init, answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    assert result.error is None
    retry = openai_server.chat_requests[1].messages[-1]["content"]
    assert "not valid JSON" in retry and '{"objects"' in retry


def test_boxes_that_stay_wrong_end_the_interpretation_early(openai_server, make_model, observation, knowledge, boxes_json):
    pixels = boxes_json(("carrot", [120, 80, 200, 140]))
    openai_server.push(pixels, pixels, pixels)
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    assert result.error.startswith("object estimator:") and "not normalised" in result.error
    assert len(openai_server.chat_requests) == 3  # no init or goal calls without objects
    assert "a_bot b_bot - robot" in result.problem_text or "a_bot - robot" in result.problem_text


def test_an_unknown_label_is_retried_with_the_closest_label(openai_server, make_model, observation, knowledge, answers, boxes_json):
    openai_server.push(boxes_json(("carrots", [0.4, 0.3, 0.5, 0.4]), ("spatula", [0.1, 0.1, 0.2, 0.2])),
                       answers.boxes, answers.init, answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    assert result.error is None
    retry = openai_server.chat_requests[1].messages[-1]["content"]
    assert "'carrots' is not one of the labels (did you mean 'carrot'?)" in retry and "'spatula'" in retry


def test_a_single_arm_task_declares_only_its_arm(openai_server, make_model, image, knowledge, boxes_json):
    init = "(:init (HandEmpty b_bot) (At apple tray) (isNotFree tray))"
    openai_server.push(boxes_json(("apple", [0.4, 0.3, 0.5, 0.4]), ("plate", [0.7, 0.6, 0.8, 0.8])),
                       init, "(:goal (and (At apple plate)))")
    observation = Observation(image_png=image, robots=("b_bot",))
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Put the apple on the plate.", observation, knowledge)
    assert result.error is None
    assert "a_bot" not in result.problem_text
    assert "- a_bot - robot" not in "\n".join(openai_server.chat_requests[1].texts())


class _NoPeeking:
    """A scene that fails the test if anyone reads it: ViLaIn must look at the image only."""

    def __getattr__(self, name):
        raise AssertionError(f"the model-driven interpreter read observation.scene.{name}")


def test_the_scene_description_is_never_read(openai_server, make_model, image, knowledge, answers):
    openai_server.push(answers.boxes, answers.init, answers.goal)
    observation = Observation(image_png=image, scene=_NoPeeking())
    assert ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge).error is None


def test_no_retries_means_one_answer_per_stage(openai_server, make_model, observation, knowledge, answers):
    openai_server.push(answers.boxes, "(:init (HandEmpty c_bot))", answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url), max_answer_retries=0).initial(
        "Slice the carrot.", observation, knowledge)
    assert "c_bot" in result.error and len(openai_server.chat_requests) == 3


def test_a_text_only_model_writes_the_initial_state_from_the_boxes_without_the_image(
        openai_server, make_model, observation, image, knowledge, answers):
    openai_server.push(answers.boxes, answers.init, answers.goal)
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url), vision=False)
    result = interpreter.initial("Slice the carrot.", observation, knowledge)
    assert result.error is None
    detector, init, goal = openai_server.chat_requests
    assert detector.images() == [image]  # the detector is a vision model and still sees it
    assert init.images() == [] and goal.images() == []
    system = init.messages[0]["content"]
    assert "not shown the camera image" in (system if isinstance(system, str) else str(system))
    assert "- plate2: [0.700, 0.600, 0.850, 0.800]" in user_text(init)  # the boxes it works from
    assert "initial_state_system_text" in result.model_calls[1]["prompt_templates"]
