"""The rules interpreter's initial problem: from a scene description and an instruction only."""

from __future__ import annotations

import sys

import pytest

from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.base import Interpreter
from vilain_tamp.interpreter.rules.goal import InstructionError
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic import builtin_domain_path, load_domain, load_knowledge, validate_problem
from vilain_tamp.world.scene.types import Item, Location, Pose, Robot, Scene

GREY = (0.5, 0.5, 0.5, 1.0)


def slicing_scene() -> Scene:
    """A cucumber on the tray, the knife in its holder, a bowl and a plate; two arms."""
    return Scene(
        name="slice-test.1",
        robots=(Robot("a_bot", Pose((0.0, -0.527, 0.75))), Robot("b_bot", Pose((0.0, 0.525, 0.75), 3.14159))),
        fixtures=(),
        locations=(
            Location("tray", "tray", (0.14, 0.0), (0.28, 0.4, 0.03), GREY),
            Location("cutting_board", "board", (-0.12, 0.035), (0.2, 0.3, 0.02), GREY),
            Location("knife_holder", "holder", (-0.3, 0.35), (0.1, 0.08, 0.06), GREY),
            Location("bowl", "bowl", (0.44, 0.0), (0.16, 0.16, 0.06), GREY),
            Location("plate", "plate", (0.42, -0.22), (0.2, 0.2, 0.015), GREY),
        ),
        items=(
            Item("cucumber", "food", "capsule", (0.21, 0.045, 0.045), GREY, Pose((0.14, -0.04, 0.8)), "tray"),
            Item("knife", "tool", "box", (0.1, 0.022, 0.028), GREY, Pose((-0.3, 0.44, 0.8)), "knife_holder"),
        ),
    )


@pytest.fixture(scope="module")
def rules_domain():
    return load_domain()


@pytest.fixture(scope="module")
def rules_knowledge():
    return load_knowledge()


@pytest.fixture
def interpreter(rules_domain, rules_knowledge) -> RulesInterpreter:
    return RulesInterpreter(rules_domain, rules_knowledge)


def test_is_an_interpreter(interpreter):
    assert isinstance(interpreter, Interpreter)
    assert interpreter.name == "rules"


def test_initial_problem_from_the_scene_validates(interpreter, rules_domain, rules_knowledge):
    result = interpreter.initial(
        "Slice the cucumber and serve it in the bowl", Observation(scene=slicing_scene()), rules_knowledge
    )
    assert result.error is None
    report = validate_problem(result.problem_text, rules_domain, cross_check=True)
    assert report.valid, report.render()
    problem = report.problem
    assert problem.name == "slice-test_1"
    assert problem.objects == {
        "a_bot": "robot",
        "b_bot": "robot",
        "tray": "location",
        "cutting_board": "location",
        "knife_holder": "location",
        "bowl": "location",
        "plate": "location",
        "cucumber": "food",
        "knife": "tool",
    }
    assert sorted(str(atom) for atom in problem.init) == [
        "(At cucumber tray)",
        "(At knife knife_holder)",
        "(HandEmpty a_bot)",
        "(HandEmpty b_bot)",
        "(ToolHolder knife_holder)",
        "(isNotFree knife_holder)",
        "(isNotFree tray)",
        "(isWorkspace cutting_board)",
    ]
    assert [str(literal) for literal in problem.goal] == ["(isSliced cucumber)", "(Served cucumber bowl)"]
    assert "CanNotReach" not in result.problem_text
    assert any("no CanNotReach" in note for note in result.notes)


def test_single_arm_task_lists_only_the_allowed_robot(interpreter, rules_domain, rules_knowledge):
    observation = Observation(scene=slicing_scene(), robots=("b_bot",))
    result = interpreter.initial("put the cucumber on the plate", observation, rules_knowledge)
    problem = validate_problem(result.problem_text, rules_domain, cross_check=False).problem
    assert [name for name, kind in problem.objects.items() if kind == "robot"] == ["b_bot"]
    assert "(HandEmpty a_bot)" not in result.problem_text and "a_bot" not in result.problem_text
    assert [str(literal) for literal in problem.goal] == ["(At cucumber plate)"]


def test_the_knowledge_argument_may_be_left_to_the_interpreter(rules_domain):
    result = RulesInterpreter(rules_domain).initial("slice the vegetable", Observation(scene=slicing_scene()), None)
    assert "(isSliced cucumber)" in result.problem_text


def test_bad_inputs_are_input_errors(interpreter, rules_knowledge):
    with pytest.raises(InputError, match="observation has none"):
        interpreter.initial("slice the cucumber", Observation(), rules_knowledge)
    with pytest.raises(InputError, match="c_bot, which scene 'slice-test.1' does not have"):
        interpreter.initial("slice the cucumber", Observation(scene=slicing_scene(), robots=("c_bot",)), rules_knowledge)
    with pytest.raises(InstructionError, match="mentions 'the apple' \\(apple\\), which is not in the scene"):
        interpreter.initial("put the apple on the plate", Observation(scene=slicing_scene()), rules_knowledge)


# Every path opened while recording; an audit hook sees io.open, os.open and pathlib alike.
_OPENED: list[str] | None = None


def _record_opens(event: str, args: tuple) -> None:
    if _OPENED is not None and event == "open" and args and isinstance(args[0], (str, bytes)):
        _OPENED.append(args[0].decode() if isinstance(args[0], bytes) else args[0])


sys.addaudithook(_record_opens)


def test_initial_opens_no_problem_file(interpreter, rules_knowledge):
    global _OPENED
    observation = Observation(scene=slicing_scene())
    _OPENED = []
    try:
        result = interpreter.initial("slice the cucumber and serve it in the bowl", observation, rules_knowledge)
    finally:
        opened, _OPENED = _OPENED, None
    assert result.error is None
    domain_file = str(builtin_domain_path())
    _OPENED = []  # the recorder itself works: reading a file is seen
    try:
        builtin_domain_path().read_text()
    finally:
        control, _OPENED = _OPENED, None
    assert domain_file in control
    assert [path for path in opened if path.endswith(".pddl") and path != domain_file] == []
    assert not any("problems" in path for path in opened)
