"""Declarative, polite and joined forms of the instruction grammar, and arm constraints.

Every sentence is read against a real benchmark scene; goals are compared literal by literal.
"""

from __future__ import annotations

import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.interpreter.rules.goal import InstructionError, parse_goal
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic import load_domain, load_knowledge, validate_problem
from vilain_tamp.tamp.facts import scene_objects


@pytest.fixture(scope="module")
def rules_knowledge():
    return load_knowledge()


def parse(task: str, number: int, instruction: str, knowledge):
    scene = load_problem(task, number).scene()
    locations = {item.name: item.on for item in scene.items}
    return parse_goal(instruction, scene_objects(scene), knowledge, locations)


def goals(task: str, number: int, instruction: str, knowledge) -> list[str]:
    return [str(literal) for literal in parse(task, number, instruction, knowledge).literals]


# (task, problem number, instruction, goal); the scene items are in the comments.
FORMS = [
    # pick_and_place 7: banana on the tray; 1: apple on the tray; 8: carrot on the tray
    ("pick_and_place", 7, "I'd like the banana in the bowl.", ["(At banana bowl)"]),
    ("pick_and_place", 1, "I would like the apple on the plate.", ["(At apple plate)"]),
    ("pick_and_place", 1, "I want the apple to be on the second plate", ["(At apple plate2)"]),
    ("pick_and_place", 8, "The board must end up holding the carrot.", ["(At carrot cutting_board)"]),
    ("pick_and_place", 8, "The bowl should hold the carrot", ["(At carrot bowl)"]),
    ("pick_and_place", 8, "The carrot should end up on the plate.", ["(At carrot plate)"]),
    ("pick_and_place", 1, "The apple has to go on the plate.", ["(At apple plate)"]),
    ("pick_and_place", 1, "The apple needs to be on the second plate", ["(At apple plate2)"]),
    ("pick_and_place", 1, "The apple must be placed in the bowl", ["(At apple bowl)"]),
    ("slice_food", 3, "Could the eggplant be sliced?", ["(isSliced eggplant)"]),
    ("slice_food", 3, "I'd like the eggplant sliced, please.", ["(isSliced eggplant)"]),
    ("slice_food", 3, "The eggplant should be sliced and served on the plate.",
     ["(isSliced eggplant)", "(Served eggplant plate)"]),
    ("slice_food", 1, "The bowl should hold the cucumber slices", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("pick_and_place", 2, "Can you slice the tomato?", ["(isSliced tomato)"]),
    ("pick_and_place", 2, "Would you put the tomato in the bowl?", ["(At tomato bowl)"]),
    ("pick_and_place", 2, "Can the tomato go in the bowl?", ["(At tomato bowl)"]),
    # pick_and_place 9: cucumber on the plate; pick_obstacle_dual 1: tomato on the plate
    ("pick_and_place", 9, "Leave the plate empty by putting the cucumber on the tray.", ["(At cucumber tray)"]),
    ("pick_obstacle_dual", 1, "Keep the plate free by moving the tomato to the bowl",
     ["(At tomato bowl)"]),
    # several goals: slice_food 7 has a cucumber and an apple on the tray
    ("slice_food", 7, "Put the apple on the plate, then slice the cucumber.", ["(At apple plate)", "(isSliced cucumber)"]),
    ("slice_food", 7, "Both put the apple on the plate and slice the cucumber",
     ["(At apple plate)", "(isSliced cucumber)"]),
    ("slice_food", 7, "Slice the cucumber as well as put the apple in the bowl",
     ["(isSliced cucumber)", "(At apple bowl)"]),
    ("slice_food", 7, "The apple should go on the plate and the cucumber should be sliced",
     ["(At apple plate)", "(isSliced cucumber)"]),
    ("slice_food", 7, "Slice the cucumber as well as the apple", ["(isSliced cucumber)", "(isSliced apple)"]),
]


@pytest.mark.parametrize("task, number, instruction, expected", FORMS, ids=[case[2] for case in FORMS])
def test_form_goals(task, number, instruction, expected, rules_knowledge):
    assert goals(task, number, instruction, rules_knowledge) == expected


def test_purpose_clause_notes_whether_the_location_ends_up_empty(rules_knowledge):
    parsed = parse("pick_and_place", 9, "Leave the plate empty by putting the cucumber on the tray", rules_knowledge)
    assert any("takes everything on plate (cucumber) elsewhere" in note for note in parsed.notes)
    # pick_and_place 10: tomato on plate2; moving the apple does not empty plate2 -- noted, no goal added
    parsed = parse("pick_and_place", 10, "Leave the second plate empty by putting the apple in the bowl", rules_knowledge)
    assert [str(literal) for literal in parsed.literals] == ["(At apple bowl)"]
    assert any("moves nothing of tomato off plate2" in note for note in parsed.notes)


# ------------------------------------------------------------------------------ arm phrases
ARMS = [
    ("Put the apple on the plate with one arm only.", ("a_bot",)),
    ("Using one arm, put the apple on the plate", ("a_bot",)),
    ("Put the apple on the plate, only b_bot.", ("b_bot",)),
    ("Use b_bot to put the apple on the plate.", ("b_bot",)),
    ("Put the apple on the plate without the left arm.", ("b_bot",)),
    ("With the right arm, put the apple on the plate", ("b_bot",)),
    ("put the apple on the plate using the left arm", ("a_bot",)),
    ("put the apple on the plate with b_bot only", ("b_bot",)),
    ("put the apple on the plate using both arms", None),
    ("put the apple on the plate", None),
]


@pytest.mark.parametrize("instruction, robots", ARMS, ids=[case[0] for case in ARMS])
def test_arm_phrases_restrict_the_robots(instruction, robots, rules_knowledge):
    parsed = parse("pick_and_place", 1, instruction, rules_knowledge)
    assert [str(literal) for literal in parsed.literals] == ["(At apple plate)"]
    assert parsed.robots == robots


def test_one_arm_choice_is_noted(rules_knowledge):
    parsed = parse("pick_and_place", 1, "put the apple on the plate with one arm only", rules_knowledge)
    assert any("chose a_bot" in note for note in parsed.notes)
    parsed = parse("pick_and_place", 1, "put the apple on the plate with the right arm", rules_knowledge)
    assert any("b_bot (the right arm) only" in note for note in parsed.notes)


@pytest.fixture(scope="module")
def rules_domain():
    return load_domain()


def robots_of(text: str, domain) -> list[str]:
    problem = validate_problem(text, domain, cross_check=False).problem
    return [name for name, kind in problem.objects.items() if kind == "robot"]


def test_arm_constraint_removes_the_other_robot_from_the_problem(rules_domain, rules_knowledge):
    interpreter = RulesInterpreter(rules_domain, rules_knowledge)
    observation = Observation(scene=load_problem("pick_and_place", 1).scene())
    result = interpreter.initial("Put the apple on the plate without the left arm.", observation, rules_knowledge)
    assert result.error is None
    assert robots_of(result.problem_text, rules_domain) == ["b_bot"]
    assert "a_bot" not in result.problem_text and "(HandEmpty b_bot)" in result.problem_text
    assert "arms restricted to b_bot (by the instruction)" in result.notes
    assert any("leaves out a_bot (the left arm)" in note for note in result.notes)
    result = interpreter.initial("put the apple on the plate using one arm", observation, rules_knowledge)
    assert robots_of(result.problem_text, rules_domain) == ["a_bot"]
    result = interpreter.initial("put the apple on the plate", observation, rules_knowledge)
    assert robots_of(result.problem_text, rules_domain) == ["a_bot", "b_bot"]


def test_arm_constraint_within_the_task_restriction(rules_domain, rules_knowledge):
    problem = load_problem("pick_obstacle_single", 1)  # the task allows a_bot only
    interpreter = RulesInterpreter(rules_domain, rules_knowledge)
    observation = Observation(scene=problem.scene(), robots=problem.robots)
    result = interpreter.initial("Using one arm, put the apple on the plate", observation, rules_knowledge)
    assert robots_of(result.problem_text, rules_domain) == ["a_bot"]
    with pytest.raises(InstructionError, match="asks for b_bot \\(the right arm\\), but the task allows only a_bot"):
        interpreter.initial("put the apple on the plate with the right arm", observation, rules_knowledge)
    with pytest.raises(InstructionError, match="leaves no arm"):
        interpreter.initial("put the apple on the plate without a_bot", observation, rules_knowledge)


# ------------------------------------------------------------------------------ refusals
def test_unreadable_declaratives_name_the_word(rules_knowledge):
    with pytest.raises(InstructionError, match="did not understand 'juggle' \\(word 4\\); expected where"):
        parse("pick_and_place", 1, "The apple should juggle", rules_knowledge)
    with pytest.raises(InstructionError, match="did not understand 'juggles' \\(word 3\\); expected what should become"):
        parse("pick_and_place", 1, "The apple juggles", rules_knowledge)
    with pytest.raises(InstructionError, match="did not understand 'juggle the apple' \\(word 1\\); expected an action"):
        parse("pick_and_place", 1, "Juggle the apple", rules_knowledge)
    with pytest.raises(InstructionError, match="did not understand 'with the apple' \\(word 5\\); expected 'by'"):
        parse("pick_and_place", 9, "Leave the plate empty with the apple", rules_knowledge)
    with pytest.raises(InstructionError, match="mentions 'the banana' \\(banana\\), which is not in the scene"):
        parse("pick_and_place", 1, "I'd like the banana in the bowl", rules_knowledge)


@pytest.mark.parametrize("sentence", [
    "Leave the plates empty by putting the apple in the bowl.",
    "Keep the two plates free by putting the apple in the bowl.",
])
def test_a_purpose_clause_over_several_places_is_refused_not_crashed(sentence, rules_knowledge):
    with pytest.raises(InstructionError, match="say which one"):
        parse("pick_and_place", 10, sentence, rules_knowledge)


@pytest.mark.parametrize("sentence", ["Slice the cucumber with the right arm only.", "Using one arm, slice the cucumber."])
def test_slicing_with_one_arm_is_refused_with_the_reason(sentence):
    problem = load_problem("slice_food", 1)
    interpreter = RulesInterpreter(load_domain(), load_knowledge())
    with pytest.raises(InstructionError, match="slicing needs both arms"):
        interpreter.initial(sentence, Observation(scene=problem.scene()), None)


@pytest.mark.parametrize("sentence, robot", [("Cut the apple with b_bot.", "a_bot"), ("Put the apple on the plate with b_bot.", "a_bot"),
                                              ("Put the apple on the plate using the left arm.", "b_bot")])
def test_with_an_arm_after_the_object_is_an_arm_phrase_not_a_tool(sentence, robot):
    problem = load_problem("pick_and_place", 1)
    interpreter = RulesInterpreter(load_domain(), load_knowledge())
    if sentence.startswith("Cut"):  # slicing needs both arms: naming one is refused, not misread as a tool
        with pytest.raises(InstructionError, match="slicing needs both arms"):
            interpreter.initial(sentence, Observation(scene=load_problem("slice_food", 11).scene()), None)
        return
    text = interpreter.initial(sentence, Observation(scene=problem.scene()), None).problem_text
    assert robot not in text


@pytest.mark.parametrize("instruction", [
    "Put the carrot on the plate, then put it on the tray.",
    "Move the carrot to the plate. After that, put it on the tray.",
])
def test_a_later_place_of_the_same_object_in_an_ordered_instruction_is_the_only_goal(instruction, rules_knowledge):
    parsed = parse("pick_and_place", 8, instruction, rules_knowledge)  # carrot on the tray
    assert [str(literal) for literal in parsed.literals] == ["(At carrot tray)"]
    assert any("first and then to the tray" in note for note in parsed.notes)


def test_two_places_for_one_object_without_an_order_are_refused(rules_knowledge):
    with pytest.raises(InstructionError, match="both at the plate and at the bowl; an object can be at one place only"):
        parse("pick_and_place", 8, "Put the carrot on the plate and put it in the bowl.", rules_knowledge)
