"""Strict reading of model answers and safe prompt filling, without any model."""

from __future__ import annotations

import pytest

from vilain_tamp.interpreter.vilain.answers import (
    AnswerError,
    LabelledBox,
    check_init,
    parse_boxes,
    parse_plan,
    parse_problem_answer,
    read_section,
    strip_fences,
)
from vilain_tamp.interpreter.vilain.estimators.prompting import fill, render
from vilain_tamp.symbolic import PlanStep, load_example_problem

OBJECTS = {"a_bot": "robot", "b_bot": "robot", "tray": "location", "carrot": "food", "knife": "tool"}


def test_fences_are_unwrapped_and_prose_around_one_fence_dropped():
    assert strip_fences("  (:init)  ") == "(:init)"
    assert strip_fences("```pddl\n(:init)\n```") == "(:init)"
    assert strip_fences("Here it is:\n```\n(:init)\n```\nHope this helps.") == "(:init)"
    with pytest.raises(AnswerError, match="several code blocks"):
        strip_fences("```\n(:init)\n```\n```\n(:goal)\n```")
    with pytest.raises(AnswerError, match="never closes"):
        strip_fences("```pddl\n(:init)")


@pytest.mark.parametrize(
    "answer, message",
    [
        ('{"objects": [{"label": "carrot", "box": [0.1, 0.1, 0.2, 0.2], "score": 0.9}]}', "exactly the keys"),
        ('{"objects": [{"label": "carrot", "box": [0.1, NaN, 0.2, 0.2]}]}', "not usable JSON"),
        ('{"objects": [{"label": "carrot", "box": [10, 10, 40, 40]}]}', "not normalised"),
        ('{"objects": [{"label": "carrot", "box": [0.3, 0.1, 0.2, 0.2]}]}', "xmin < xmax"),
        ('{"objects": [{"label": "carrot", "box": [true, 0.1, 0.2, 0.2]}]}', "four numbers"),
        ('{"objects": [{"label": " ", "box": [0.1, 0.1, 0.2, 0.2]}]}', "non-empty string"),
        ('{"boxes": []}', "single key"),
        ('"carrot"', "expected a list"),
        ("[" * 100_000 + "]" * 100_000, "JSON"),
    ],
)
def test_malformed_boxes_are_rejected_with_a_reason(answer, message):
    with pytest.raises(AnswerError, match=message):
        parse_boxes(answer)


def test_boxes_may_be_a_bare_list_and_overlap_is_measured():
    (first, second) = parse_boxes('[{"label": "plate", "box": [0, 0, 0.5, 0.5]}, {"label": "plate", "box": [0.25, 0, 0.75, 0.5]}]')
    assert first == LabelledBox("plate", 0.0, 0.0, 0.5, 0.5)
    assert first.iou(second) == pytest.approx(1 / 3)


@pytest.mark.parametrize(
    "answer, message",
    [
        ("(define (problem p) (:domain cooking) (:init (HandEmpty a_bot)))", "not a whole"),
        ("The initial state is (:init (HandEmpty a_bot))", "outside the"),
        ("(:init (HandEmpty a_bot)) (:init (HandEmpty b_bot))", "2 :init sections"),
        ("(:goal (and (HandEmpty a_bot)))", "expected the answer to be"),
        ("", "empty"),
    ],
)
def test_a_section_answer_must_be_exactly_the_section(answer, message):
    with pytest.raises(AnswerError, match=message):
        read_section(answer, ":init")


def test_init_facts_are_checked_against_the_objects_and_the_domain(domain):
    assert len(check_init("(:init (HandEmpty a_bot) (At carrot tray))", OBJECTS, domain)) == 2
    with pytest.raises(AnswerError) as caught:
        check_init("(:init (At tray carrot) (Handempty c_bot))", OBJECTS, domain)
    text = str(caught.value)
    assert "type_mismatch" in text and "'c_bot' is not declared" in text
    assert caught.value.section == "(:init (At tray carrot) (Handempty c_bot))"


def test_a_full_problem_answer_is_validated(domain):
    from vilain_tamp.symbolic.problem import write_problem

    problem = load_example_problem("slice_food", domain)
    assert parse_problem_answer("```\n" + write_problem(problem) + "```", domain) == problem
    with pytest.raises(AnswerError, match="not a valid problem"):
        parse_problem_answer(write_problem(problem).replace("isSliced", "Sliced"), domain)


def test_plan_entries_are_strings_or_objects_resolved_to_canonical_names(domain):
    steps = parse_plan('{"plan": ["(PICK B_BOT Carrot tray)", {"action": "place", "args": ["b_bot", "carrot", "tray"]}]}',
                       domain, OBJECTS)
    assert steps == [PlanStep("pick", ("b_bot", "carrot", "tray")), PlanStep("place", ("b_bot", "carrot", "tray"))]
    with pytest.raises(AnswerError) as caught:
        parse_plan('["(pick b_bot carrot)", "(grab b_bot carrot tray)", "(pick b_bot spoon tray)", '
                   '"(pick tray carrot tray)", "pick b_bot carrot tray", []]', domain, OBJECTS)
    text = str(caught.value)
    assert "step 1" in text and "takes 3 arguments" in text
    assert "step 2" in text and "'grab' is not an action of domain cooking" in text
    assert "step 3" in text and "'spoon' is not one of the objects" in text
    assert "step 4" in text and "'tray' is a location, but ?robot of pick must be a robot" in text
    assert "step 5" in text and "in parentheses" in text
    assert "step 6" in text


def test_filling_a_prompt_never_rescans_inserted_text():
    assert fill("A {x} and {y}.", {"x": "{y}", "y": "b"}) == "A {y} and b.\n"
    assert "{labels}" in render("retry", problems="the label {labels} is odd", expected="{expected}")
    with pytest.raises(KeyError, match="missing"):
        fill("A {x} and {y}.", {"x": "a"})
    with pytest.raises(KeyError, match="unexpected"):
        fill("A {x}.", {"x": "a", "z": "c"})
