"""The instruction grammar of the rules interpreter: exact goals for each construct, clear errors."""

from __future__ import annotations

import pytest

from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.rules.goal import InstructionError, parse_goal, tokenize
from vilain_tamp.symbolic import load_knowledge

OBJECTS = {
    "a_bot": "robot",
    "b_bot": "robot",
    "tray": "location",
    "cutting_board": "location",
    "knife_holder": "location",
    "plate": "location",
    "plate2": "location",
    "bowl": "location",
    "apple": "food",
    "tomato": "food",
    "cucumber": "food",
    "carrot": "food",
    "knife": "tool",
}
# The apple stands on the first plate; everything else on the tray, the knife in its holder.
LOCATIONS = {"apple": "plate", "tomato": "tray", "cucumber": "tray", "carrot": "tray", "knife": "knife_holder"}


@pytest.fixture(scope="module")
def rules_knowledge():
    return load_knowledge()


def goals(instruction: str, knowledge, objects=OBJECTS, locations=LOCATIONS) -> list[str]:
    return [str(literal) for literal in parse_goal(instruction, objects, knowledge, locations).literals]


CASES = [
    # put/place/move/bring/transfer/set with each preposition
    ("Put the tomato on the plate2", ["(At tomato plate2)"]),
    ("place the tomato onto the bowl", ["(At tomato bowl)"]),
    ("Move the cucumber into the bowl.", ["(At cucumber bowl)"]),
    ("bring the carrot to the cutting board", ["(At carrot cutting_board)"]),
    ("Transfer the tomato in the bowl", ["(At tomato bowl)"]),
    ("set the carrot on top of plate two", ["(At carrot plate2)"]),
    ("take the tomato over to the bowl", ["(At tomato bowl)"]),
    ("move the apple from the plate to the bowl", ["(At apple bowl)"]),
    ("put the knife back in the knife holder", ["(At knife knife_holder)"]),
    ("place the knife on the board", ["(At knife cutting_board)"]),
    ("Move the tomato onto the cutting-board", ["(At tomato cutting_board)"]),
    ("put the tomato on the cutting_board", ["(At tomato cutting_board)"]),
    # politeness, articles, sentence punctuation
    ("Could you please put the tomato in the bowl?", ["(At tomato bowl)"]),
    ("I'd like you to move a tomato to the bowl, thank you!", ["(At tomato bowl)"]),
    # numbered and ordinal names
    ("Bring the tomato to plate 2", ["(At tomato plate2)"]),
    ("put the tomato on the second plate", ["(At tomato plate2)"]),
    # "another plate" / "the other plate": not the plate the item stands on
    ("Move the apple to the other plate", ["(At apple plate2)"]),
    ("put the apple on another plate", ["(At apple plate2)"]),
    ("put the tomato on an empty plate", ["(At tomato plate2)"]),
    ("put the tomato on the other plate", ["(At tomato plate2)"]),  # the plate not in use (the apple is on plate)
    # conjunctions, elliptical second part
    ("put the apple on the plate2 and the tomato in the bowl", ["(At apple plate2)", "(At tomato bowl)"]),
    (
        "put the tomato on plate 2, the cucumber in the bowl and the knife on the tray",
        ["(At tomato plate2)", "(At cucumber bowl)", "(At knife tray)"],
    ),
    ("pick up the knife and put it on the cutting board", ["(At knife cutting_board)"]),
    ("put the tomato in the bowl and slice the cucumber.", ["(At tomato bowl)", "(isSliced cucumber)"]),
    ("Using only one arm, move the tomato to the bowl", ["(At tomato bowl)"]),
    ("put the tomato on plate 2 with b_bot only", ["(At tomato plate2)"]),
    # slicing
    ("Slice the cucumber", ["(isSliced cucumber)"]),
    ("cut the tomato in half", ["(isSliced tomato)"]),
    ("chop up the carrot into small pieces", ["(isSliced carrot)"]),
    ("slice the carrot and the cucumber", ["(isSliced carrot)", "(isSliced cucumber)"]),
    ("Please slice the carrot, the cucumber and the tomato", ["(isSliced carrot)", "(isSliced cucumber)", "(isSliced tomato)"]),
    # categories and descriptions from the knowledge, plurals, "both", "all"
    ("slice both vegetables", ["(isSliced cucumber)", "(isSliced carrot)"]),
    ("slice all the fruits", ["(isSliced apple)", "(isSliced tomato)"]),
    ("slice the orange vegetable", ["(isSliced carrot)"]),
    ("cut the long green vegetable into thin slices", ["(isSliced cucumber)"]),
    # slice and serve, anaphora
    ("Slice the cucumber and serve it in the bowl", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    (
        "Slice both vegetables and serve them in the bowl",
        ["(isSliced cucumber)", "(isSliced carrot)", "(Served cucumber bowl)", "(Served carrot bowl)"],
    ),
    (
        "Slice the cucumber and the carrot and put the slices together in the bowl",
        ["(isSliced cucumber)", "(isSliced carrot)", "(Served cucumber bowl)", "(Served carrot bowl)"],
    ),
    ("serve the sliced carrot on the plate2", ["(isSliced carrot)", "(Served carrot plate2)"]),
    ("chop the cucumber, then put the slices in the bowl", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("slice the cucumber and put it into the bowl", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("slice and serve the cucumber in the bowl", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("serve the cucumber slices in the bowl", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    ("serve the slices of the carrot on plate2", ["(isSliced carrot)", "(Served carrot plate2)"]),
    ("Slice the cucumber. Then serve it in the bowl!", ["(isSliced cucumber)", "(Served cucumber bowl)"]),
    (
        "slice the cucumber on the cutting board with the knife and serve it in the bowl",
        ["(isSliced cucumber)", "(Served cucumber bowl)"],
    ),
    (
        "slice the cucumber and the carrot and serve the cucumber in the bowl and the carrot on plate 2",
        ["(isSliced cucumber)", "(isSliced carrot)", "(Served cucumber bowl)", "(Served carrot plate2)"],
    ),
    (
        "First slice the carrot, then place the pieces onto the second plate",
        ["(isSliced carrot)", "(Served carrot plate2)"],
    ),
    # placing before slicing stays an At goal
    ("put the cucumber on the cutting board and slice it", ["(At cucumber cutting_board)", "(isSliced cucumber)"]),
]


@pytest.mark.parametrize("instruction, expected", CASES, ids=[case[0] for case in CASES])
def test_instruction_goals(instruction, expected, rules_knowledge):
    assert goals(instruction, rules_knowledge) == expected


def test_many_phrasings_are_covered():
    assert len(CASES) >= 25


def test_mentions_and_notes_record_the_choices(rules_knowledge):
    parsed = parse_goal("Move the apple to the other plate", OBJECTS, rules_knowledge, LOCATIONS)
    assert parsed.mentions == ("apple", "plate2")
    assert any("plate2" in note and "not plate" in note for note in parsed.notes)
    parsed = parse_goal("slice both vegetables and serve them in the bowl", OBJECTS, rules_knowledge, LOCATIONS)
    assert parsed.mentions == ("cucumber", "carrot", "bowl")
    assert any("'them' refers to cucumber, carrot" in note for note in parsed.notes)


def test_the_plate_is_the_only_plate_there_is(rules_knowledge):
    objects = {"a_bot": "robot", "tray": "location", "plate2": "location", "apple": "food"}
    assert goals("put the apple on the plate", rules_knowledge, objects, {"apple": "tray"}) == ["(At apple plate2)"]


def test_categories_resolve_against_the_problem_objects(rules_knowledge):
    objects = {"a_bot": "robot", "tray": "location", "bowl": "location", "banana": "food", "potato": "food"}
    assert goals("slice the fruit and serve it in the bowl", rules_knowledge, objects, {}) == [
        "(isSliced banana)",
        "(Served banana bowl)",
    ]
    assert goals("cut the veggie", rules_knowledge, objects, {}) == ["(isSliced potato)"]


def test_tokenizer_keeps_names_and_drops_quotes():
    assert tokenize("Put the 'apple' on plate_2, please!") == ["put", "the", "apple", "on", "plate_2", ",", "please", "!"]
    assert tokenize("cutting-board") == ["cutting", "board"]


# ------------------------------------------------------------------------------------ errors
def error_of(instruction: str, knowledge, objects=OBJECTS) -> InstructionError:
    with pytest.raises(InstructionError) as caught:
        parse_goal(instruction, objects, knowledge, LOCATIONS)
    assert isinstance(caught.value, InputError)
    assert "\n" not in str(caught.value)
    return caught.value


def test_unreadable_verb_says_which_words_and_what_was_expected(rules_knowledge):
    error = error_of("Juggle the apple", rules_knowledge)
    assert "did not understand 'juggle the apple' (word 1)" in str(error)
    assert "expected an action (put, place, move" in str(error)
    assert error.words == "juggle the apple"


def test_unknown_word_as_an_object(rules_knowledge):
    error = error_of("slice the zorble", rules_knowledge)
    assert "did not understand 'zorble' (word 3)" in str(error)
    assert "a food of the scene (apple, tomato, cucumber, carrot)" in str(error)


def test_missing_destination(rules_knowledge):
    error = error_of("put the apple", rules_knowledge)
    assert "ends too early after 'put the apple'" in str(error)
    assert "'on', 'onto', 'in', 'into' or 'to' and a location" in str(error)


def test_words_between_actions(rules_knowledge):
    error = error_of("put the apple on the plate2 the tomato", rules_knowledge)
    assert "did not understand 'the tomato' (word 7)" in str(error)
    assert "'and', 'then' or a comma" in str(error)


def test_object_not_in_the_scene_is_named_with_what_is_there(rules_knowledge):
    error = error_of("put the banana on the plate", rules_knowledge)
    assert "mentions 'the banana' (banana), which is not in the scene" in str(error)
    assert "items: apple, tomato, cucumber, carrot, knife" in str(error)
    assert "locations: tray, cutting_board, knife_holder, plate, plate2, bowl" in str(error)
    error = error_of("put the apple on plate 3", rules_knowledge)
    assert "'plate 3' (plate3), which is not in the scene" in str(error)
    objects = {name: kind for name, kind in OBJECTS.items() if name != "bowl"}
    error = error_of("slice the carrot and serve it in the bowl", rules_knowledge, objects)
    assert "(bowl), which is not in the scene" in str(error)


def test_ambiguous_category_lists_the_candidates(rules_knowledge):
    error = error_of("slice the vegetable", rules_knowledge)
    assert "'the vegetable' is ambiguous: the scene has 2 vegetables (cucumber, carrot)" in str(error)
    three_plates = dict(OBJECTS, plate3="location")
    with pytest.raises(InstructionError, match="ambiguous: the scene has 3 plates \\(plate, plate2, plate3\\)"):
        parse_goal("put the tomato on the other plate", three_plates, rules_knowledge, {"tomato": "tray"})


def test_category_with_no_member(rules_knowledge):
    objects = {"a_bot": "robot", "tray": "location", "carrot": "food"}
    error = error_of("slice the fruit", rules_knowledge, objects)
    assert "the scene has no fruit" in str(error)


def test_wrong_kind_of_object(rules_knowledge):
    assert "knife, a tool, but the instruction needs a food" in str(error_of("slice the knife", rules_knowledge))
    assert "a_bot, a robot" in str(error_of("put the apple on a_bot", rules_knowledge))


def test_pronoun_without_antecedent(rules_knowledge):
    assert "'it' has nothing to refer to" in str(error_of("slice it", rules_knowledge))


def test_both_needs_two(rules_knowledge):
    objects = {"a_bot": "robot", "tray": "location", "carrot": "food", "cucumber": "food", "potato": "food"}
    assert "asks for 2 vegetables, but the scene has 3" in str(error_of("slice both vegetables", rules_knowledge, objects))


def test_no_goal_and_empty_instructions(rules_knowledge):
    assert "gives no goal" in str(error_of("pick up the apple", rules_knowledge))
    assert "empty" in str(error_of("   ", rules_knowledge))
    assert "no words" in str(error_of("?!", rules_knowledge))
