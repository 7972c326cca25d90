"""The semantic reader on real benchmark scenes: the forms people use, the notes, and the refusals.

Each sentence is read by the rules interpreter's `parse_goal` with what the interpreter gives it:
the scene's objects, where items stand, where things appear in the camera image and the
workspace. Refusals are one line and name what could not be placed.
"""

from __future__ import annotations

import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.interpreter.rules.goal import InstructionError, parse_goal
from vilain_tamp.interpreter.rules.phrasing import Setting
from vilain_tamp.symbolic import load_knowledge

KNOWLEDGE = load_knowledge()


def read(task: str, number: int, instruction: str):
    problem = load_problem(task, number)
    setting = Setting.of_scene(problem.scene(), KNOWLEDGE, problem.robots)
    return parse_goal(instruction, knowledge=KNOWLEDGE, **setting.reading_inputs())


def goals(task: str, number: int, instruction: str) -> list[str]:
    return [str(literal) for literal in read(task, number, instruction).literals]


def refusal(task: str, number: int, instruction: str) -> str:
    with pytest.raises(InstructionError) as caught:
        read(task, number, instruction)
    assert "\n" not in str(caught.value)
    return str(caught.value)


# pick_obstacle_dual 1: apple on the tray, tomato on the plate (the left one in the image), plate2 on the right.
# slice_and_serve 7: cucumber and carrot on the tray. pick_and_place 6: apple on plate2.
FORMS = [
    # bare requests, declaratives, return
    ("pick_and_place", 1, "The apple to the plate, please.", ["(At apple plate)"]),
    ("pick_and_place", 1, "Return the apple to the tray.", ["(At apple tray)"]),
    ("pick_and_place", 1, "The apple belongs in the bowl.", ["(At apple bowl)"]),
    ("pick_and_place", 1, "The bowl is where the apple goes.", ["(At apple bowl)"]),
    ("pick_and_place", 1, "On the cutting board, put the apple.", ["(At apple cutting_board)"]),
    ("pick_and_place", 1, "Hello, robot, if you can, please, put the apple in the bowl.", ["(At apple bowl)"]),
    # places by side in the image, relation, category
    ("pick_and_place", 1, "Put the fruit on the right plate.", ["(At apple plate2)"]),
    ("pick_and_place", 1, "Put the apple on the plate on the left.", ["(At apple plate)"]),
    ("pick_and_place", 1, "Put the apple on a plate (the right-hand one).", ["(At apple plate2)"]),
    ("pick_and_place", 6, "Move the apple to the other plate.", ["(At apple plate)"]),
    ("pick_obstacle_dual", 1, "Put the apple in the bowl and then on the plate with the tomato.",
     ["(At apple plate)"]),
    # obstacles: make room, clear first, there is ... there
    ("pick_obstacle_dual", 1, "Make room on the plate and put the apple there.", ["(At apple plate)"]),
    ("pick_obstacle_dual", 1, "Clear the plate if needed, then put the apple on it.", ["(At apple plate)"]),
    ("pick_obstacle_dual", 1, "There is a tomato on the plate; I still want the apple placed there.",
     ["(At apple plate)"]),
    ("pick_obstacle_dual", 1, "Move the tomato out of the way and put the apple on the plate.", ["(At apple plate)"]),
    # keep: the item's current place joins the goal
    ("pick_obstacle_dual", 1, "Put the apple in the bowl, leaving the tomato alone.",
     ["(At apple bowl)", "(At tomato plate)"]),
    ("pick_obstacle_dual", 1, "Put the apple in the bowl and leave the tomato where it is.",
     ["(At apple bowl)", "(At tomato plate)"]),
    ("pick_obstacle_dual", 1, "Without moving the tomato, put the apple in the bowl.",
     ["(At apple bowl)", "(At tomato plate)"]),
    # participles, clauses around the action, noun compounds, order words
    ("slice_and_serve", 1, "Serve the cucumber, sliced, in the bowl.", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("slice_and_serve", 1, "After slicing the cucumber, serve it in the bowl.",
     ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("slice_and_serve", 1, "Before serving the cucumber in the bowl, slice it.",
     ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("slice_and_serve", 1, "Cucumber slices in the bowl, please.", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("slice_and_serve", 1, "The cucumber should end up sliced in the bowl.",
     ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("slice_and_serve", 7, "Slice the cucumber and the carrot; the cucumber goes in the bowl and the carrot on the plate.",
     ["(isSliced cucumber)", "(isSliced carrot)", "(Served cucumber bowl)", "(Served carrot plate)"]),
    ("slice_food", 1, "The cucumber needs slicing.", ["(isSliced cucumber)"]),
    ("slice_food", 1, "Let's get the cucumber cut.", ["(isSliced cucumber)"]),
    # placing before slicing stays a place
    ("slice_food", 1, "Put the cucumber on the cutting board, then slice it.",
     ["(At cucumber cutting_board)", "(isSliced cucumber)"]),
]


@pytest.mark.parametrize("task, number, instruction, expected", FORMS, ids=[case[2] for case in FORMS])
def test_forms_read_to_their_goal(task, number, instruction, expected) -> None:
    assert goals(task, number, instruction) == expected


def test_sides_come_from_the_camera_image_and_are_noted() -> None:
    parsed = read("pick_and_place", 1, "Put the apple on the plate on the right.")
    assert any("plate2, the one on the right of the camera image" in note for note in parsed.notes)


def test_clear_is_satisfied_by_the_placement_and_says_so() -> None:
    parsed = read("pick_obstacle_dual", 1, "Clear the plate first, then put the apple on it.")
    assert any("(At apple plate) needs plate free, so the plan takes tomato off it first" in note
               for note in parsed.notes)


@pytest.mark.parametrize("instruction, words", [
    ("Clear the plate.", "does not say where the tomato should go"),  # nothing needs it free: where to?
    ("Put the apple on the plate and leave the tomato where it is.", "the tomato, which is to stay"),
    ("Put the apple on the plate or in the bowl.", "leaves a choice"),
    ("Don't put the apple on the plate.", "cannot follow 'do not put'"),
    ("Put the apple on the plate if it is free.", "did not understand"),
    ("Swap the apple and the tomato.", "did not understand 'swap"),
    ("The apple is on the plate.", "says the apple is at the plate, but the scene has it at the tray"),
    ("Put the apple on the middle plate.", "none is in the middle"),
])
def test_what_would_be_misread_is_refused_with_the_reason(instruction: str, words: str) -> None:
    assert words in refusal("pick_obstacle_dual", 1, instruction)


def test_slicing_on_a_plate_is_refused_not_served() -> None:
    assert "slicing is done on the cutting board" in refusal("slice_food", 1, "Slice the cucumber on the plate.")
    assert goals("slice_food", 1, "Slice the cucumber on the cutting board.") == ["(isSliced cucumber)"]


def test_unknown_words_are_named_with_their_number() -> None:
    message = refusal("pick_and_place", 1, "Put the apple on the plate, gently wobbling it.")
    assert "did not understand 'wobbling it' (word 8)" in message


def test_one_arm_without_a_scene_chooser_takes_the_first_and_says_so() -> None:
    parsed = read("pick_and_place", 1, "Only use one robot: move the apple to the plate.")
    assert parsed.robots == ("a_bot",)
    assert any("no reachability was given" in note for note in parsed.notes)


def test_an_instruction_too_long_to_be_a_request_is_refused_at_once() -> None:
    message = refusal("pick_and_place", 1, "please place " * 5000)
    assert "it is 10000 words long, and the reader takes up to 300" in message
