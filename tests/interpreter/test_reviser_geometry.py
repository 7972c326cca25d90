"""The rules reviser on the motion level's geometric feedback: state mismatches, objects that do not
fit, arm–arm and wall collisions, and failed re-validation.

Problems are the benchmark's own (`data/benchmark/<task>/<NN>/problem.pddl`) read with the real
domain; feedback is built by hand as the motion level builds it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import vilain_tamp
from vilain_tamp.contract.failures import Failure, Part, Phase
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History, Proposal
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.interpreter.rules.reviser import revise_problem
from vilain_tamp.interpreter.rules.revision.wording import location_words
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic import Atom, load_domain, load_knowledge, validate_problem
from vilain_tamp.world.scene.types import Item, Location, Pose, Robot, Scene

BENCHMARK = Path(vilain_tamp.__file__).parent / "data" / "benchmark"
GREY = (0.5, 0.5, 0.5, 1.0)


@pytest.fixture(scope="module")
def domain():
    return load_domain()


def benchmark_problem(task: str, number: int) -> str:
    return (BENCHMARK / task / f"{number:02d}" / "problem.pddl").read_text()


def init_of(text: str, domain) -> set[str]:
    report = validate_problem(text, domain, cross_check=False)
    assert report.valid, report.render()
    return {str(atom) for atom in report.problem.init}


def goal_of(text: str, domain) -> list[str]:
    report = validate_problem(text, domain, cross_check=False)
    assert report.valid, report.render()
    return [str(literal) for literal in report.problem.goal]


def motion(action: str, robot: str, *objects: str, reason: str, failures=(), step: int = 1,
           collision=None, parts=None, kind: str = "motion_failure") -> Feedback:
    """Motion feedback as the motion level writes it (`parts`: what the bodies of `collision` are)."""
    return Feedback(source="motion", kind=kind, summary="", trace="", message=f"{robot} failed {action}",
                    failures=list(failures), failed_step=step, failed_action=action, robot=robot,
                    objects=tuple(objects), reason=reason, collision=collision, parts=parts)


def mismatch(action: str, robot: str, *objects: str, obj: str, expected: str, actual: str, step: int = 1) -> Feedback:
    step_text = " ".join((action, robot, *objects))
    failure = Failure(
        stage_path=("plan", f"{action}_{step}", "check arguments"), kind="state_mismatch",
        comment=f"the step '{step_text}' contradicts the world: the {obj} is {actual}, not {expected}",
        robot=robot, objects=(obj,), stage_type="CheckArguments",
        details=_mismatch_details(obj, expected, actual),
    )
    return motion(action, robot, *objects, reason="state_mismatch", failures=[failure], step=step)


def _mismatch_details(obj: str, expected: str, actual: str) -> dict:
    """The structured details the motion level records with the words (motion/arguments.py)."""
    data: dict = {"object": obj, "expected": expected, "actual": actual}
    if " on " in f" {expected}":
        data["expected_on"] = expected.split("on ", 1)[1]
    if actual == "not in the scene":
        data["present"] = False
    if actual.startswith("on "):
        data["actual_on"] = actual[3:].split(",")[0]
    for how in ("held", "fixtured"):
        if f"{how} by " in actual:
            data["hold"], data["holder"] = how, actual.split(f"{how} by ", 1)[1].split(",")[0]
    return data


def too_big(action: str, robot: str, *objects: str, obj: str, location: str, length: float = 0.17,
            usable: float = 0.144, step: int = 2) -> Feedback:
    failure = Failure(
        stage_path=("plan", f"{action}_{step}", "check fit"), kind="does_not_fit",
        comment=f"the {obj} ({length:.3f} x 0.034 m) does not fit in the {location} (usable {usable:.3f} m across)",
        robot=robot, objects=(obj, location), stage_type="CheckFit",
        details={"object_extent": [length, 0.034], "usable_extent": [usable, usable], "location": location},
    )
    return motion(action, robot, *objects, reason="does_not_fit", failures=[failure], step=step)


def notes_of(revision) -> str:
    return "\n".join(revision.notes)


# ------------------------------------------------------------------------------------ state mismatch
def test_a_misplaced_object_is_moved_to_where_the_world_has_it(domain):
    initial = benchmark_problem("slice_food", 1)
    feedback = mismatch("pick", "a_bot", "cucumber", "tray", obj="cucumber", expected="on tray",
                        actual="on cutting_board")
    revision = revise_problem(initial, feedback, History(), domain)
    assert revision.changed and revision.error is None and revision.infeasible is None
    before, after = init_of(initial, domain), init_of(revision.problem_text, domain)
    assert before - after == {"(At cucumber tray)", "(isNotFree tray)"}
    assert after - before == {"(At cucumber cutting_board)", "(isNotFree cutting_board)"}
    assert set(revision.removed) == {Atom("At", ("cucumber", "tray")), Atom("isNotFree", ("tray",))}
    assert set(revision.added) == {Atom("At", ("cucumber", "cutting_board")), Atom("isNotFree", ("cutting_board",))}
    notes = notes_of(revision)
    assert ("removed (At cucumber tray) and added (At cucumber cutting_board): the motion level reports the "
            "cucumber is on cutting_board") in notes
    assert "removed (isNotFree tray): the problem puts nothing else on tray" in notes
    assert "added (isNotFree cutting_board): the cucumber occupies cutting_board" in notes


def test_a_location_that_holds_something_else_stays_not_free(domain):
    # pick_obstacle_dual/01: the tomato is on the plate; the world has the apple there too.
    initial = benchmark_problem("pick_obstacle_dual", 1)
    feedback = mismatch("pick", "b_bot", "apple", "tray", obj="apple", expected="on tray", actual="on plate")
    revision = revise_problem(initial, feedback, History(), domain)
    before, after = init_of(initial, domain), init_of(revision.problem_text, domain)
    assert before - after == {"(At apple tray)", "(isNotFree tray)"}
    assert after - before == {"(At apple plate)"}  # (isNotFree plate) was already there: no duplicate
    assert revision.problem_text.count("(isNotFree plate)") == 1


def test_a_fixtured_object_elsewhere_is_moved_and_the_fixturing_noted(domain):
    initial = benchmark_problem("slice_food", 1)
    feedback = mismatch("pick", "b_bot", "cucumber", "tray", obj="cucumber", expected="on tray",
                        actual="on cutting_board, fixtured by a_bot")
    revision = revise_problem(initial, feedback, History(), domain)
    after = init_of(revision.problem_text, domain)
    assert "(At cucumber cutting_board)" in after and "(At cucumber tray)" not in after
    assert not any(fact.startswith(("(isFixtured", "(isFixturing", "(CanNotReach b_bot")) for fact in after)
    assert "the cucumber is also fixtured by a_bot in the world" in notes_of(revision)


def test_the_same_correction_is_not_made_again(domain):
    """Revision 1 moved the cucumber to the board; the world now says the tray: flip-flopping would loop."""
    initial = benchmark_problem("slice_food", 1)
    first_feedback = mismatch("pick", "a_bot", "cucumber", "tray", obj="cucumber", expected="on tray",
                              actual="on cutting_board")
    first = revise_problem(initial, first_feedback, History(), domain)
    history = History().appended(Proposal(problem_text=first.problem_text), first_feedback)
    back = mismatch("pick", "a_bot", "cucumber", "cutting_board", obj="cucumber", expected="on cutting_board",
                    actual="on tray")
    second = revise_problem(initial, back, history, domain)
    assert not second.changed and second.problem_text == first.problem_text
    notes = notes_of(second)
    assert "revision 1 already added (At cucumber cutting_board), removed (At cucumber tray)" in notes
    assert "would loop" in notes and "identical to the previous one" in notes


def test_the_same_mismatch_again_changes_nothing(domain):
    initial = benchmark_problem("slice_food", 1)
    feedback = mismatch("pick", "a_bot", "cucumber", "tray", obj="cucumber", expected="on tray",
                        actual="on cutting_board")
    first = revise_problem(initial, feedback, History(), domain)
    history = History().appended(Proposal(problem_text=first.problem_text), feedback)
    second = revise_problem(initial, feedback, history, domain)
    assert not second.changed and second.problem_text == first.problem_text
    assert ("the problem already puts the cucumber on cutting_board and nowhere else (revision 1 already added "
            "(At cucumber cutting_board)") in notes_of(second)


def test_a_mismatch_from_earlier_steps_does_not_touch_the_initial_state(domain):
    """The step expects the cucumber on the plate, where only the plan put it: the initial state is right."""
    initial = benchmark_problem("slice_food", 1)
    feedback = mismatch("pick", "a_bot", "cucumber", "plate", obj="cucumber", expected="on plate",
                        actual="on bowl", step=4)
    revision = revise_problem(initial, feedback, History(), domain)
    assert not revision.changed and revision.problem_text == initial
    assert "got there by earlier steps of the plan" in notes_of(revision)


def test_an_object_the_other_arm_holds_down_sends_the_planner_to_that_arm(domain):
    initial = benchmark_problem("slice_food", 1)
    feedback = mismatch("pick", "a_bot", "cucumber", "tray", obj="cucumber", expected="free on tray",
                        actual="fixtured by b_bot")
    revision = revise_problem(initial, feedback, History(), domain)
    assert init_of(revision.problem_text, domain) - init_of(initial, domain) == {"(CanNotReach a_bot cucumber tray)"}
    assert revision.added == (Atom("CanNotReach", ("a_bot", "cucumber", "tray")),)
    assert any(note.startswith("added (CanNotReach a_bot cucumber tray): the motion level reports the cucumber is "
                               "fixtured by b_bot") for note in revision.notes)
    # The same mismatch again: the fact is there, so it cannot help a second time.
    history = History().appended(Proposal(problem_text=revision.problem_text), feedback)
    again = revise_problem(initial, feedback, history, domain)
    assert not again.changed and again.problem_text == revision.problem_text
    assert "already in the problem or was withdrawn, so it cannot help again" in notes_of(again)


def test_the_slices_of_a_food_held_by_the_other_arm_blame_the_source(domain):
    initial = benchmark_problem("slice_and_serve", 1)
    # the world's body is the cucumber's slices; the motion level names it as the problem does, the cucumber
    feedback = mismatch("serve_food", "b_bot", "cucumber", "cutting_board", "bowl", obj="cucumber",
                        expected="on cutting_board", actual="held by a_bot", step=7)
    revision = revise_problem(initial, feedback, History(), domain)
    assert init_of(revision.problem_text, domain) - init_of(initial, domain) == {
        "(CanNotReach b_bot cucumber cutting_board)"
    }


def test_an_arm_that_holds_the_object_itself_gets_no_fact(domain):
    initial = benchmark_problem("slice_food", 1)
    feedback = mismatch("slice", "b_bot", "knife", "cucumber", "cutting_board", obj="cucumber",
                        expected="fixtured by the other arm", actual="fixtured by b_bot", step=5)
    revision = revise_problem(initial, feedback, History(), domain)
    assert not revision.changed and revision.problem_text == initial
    assert "b_bot itself holds it" in notes_of(revision)


def test_a_busy_gripper_has_no_rule(domain):
    initial = benchmark_problem("slice_food", 1)
    feedback = mismatch("pick", "a_bot", "cucumber", "tray", obj="a_bot", expected="hand empty",
                        actual="holding knife", step=3)
    revision = revise_problem(initial, feedback, History(), domain)
    assert not revision.changed and revision.problem_text == initial
    assert "no rule for what an arm holds in the middle of a plan" in notes_of(revision)


def test_an_object_not_in_the_scene_is_dropped(domain):
    initial = benchmark_problem("pick_obstacle_dual", 1)
    feedback = mismatch("pick", "a_bot", "tomato", "plate", obj="tomato", expected="on plate",
                        actual="not in the scene")
    revision = revise_problem(initial, feedback, History(), domain)
    report = validate_problem(revision.problem_text, domain, cross_check=False)
    assert report.valid and "tomato" not in report.problem.objects
    assert init_of(initial, domain) - init_of(revision.problem_text, domain) == {"(At tomato plate)"}
    assert "dropped object tomato: the motion level reports the tomato is not in the scene" in notes_of(revision)


# ------------------------------------------------------------------------------------ does not fit
def test_an_object_too_big_for_the_named_location_is_infeasible(domain):
    initial = benchmark_problem("slice_and_serve", 2)  # "Slice the carrot and serve it on the plate."
    feedback = too_big("serve_food", "b_bot", "carrot", "cutting_board", "plate", obj="carrot", location="plate")
    revision = revise_problem(initial, feedback, History(), domain,
                              instruction="Slice the carrot and serve it on the plate.")
    assert not revision.changed and revision.problem_text == initial
    assert revision.error is None
    assert revision.infeasible == ("the carrot (0.170 m) does not fit the plate (0.144 m usable); the instruction "
                                   "asks for the plate, so the goal is kept and the task cannot be done")
    assert revision.infeasible in revision.notes


def test_without_the_instruction_the_goal_is_kept(domain):
    initial = benchmark_problem("slice_and_serve", 2)
    feedback = too_big("serve_food", "b_bot", "carrot", "cutting_board", "plate", obj="carrot", location="plate")
    revision = revise_problem(initial, feedback, History(), domain)
    assert not revision.changed and revision.infeasible is not None
    assert "was not told the instruction" in revision.infeasible


def test_an_open_instruction_moves_the_goal_then_never_back(domain):
    """'somewhere other than the tray': plate too small -> plate2; plate2 too small -> bowl; and so on."""
    initial = benchmark_problem("slice_and_serve", 2)
    instruction = "Slice the carrot and serve it somewhere other than the tray."
    first_feedback = too_big("serve_food", "b_bot", "carrot", "cutting_board", "plate", obj="carrot",
                             location="plate")
    first = revise_problem(initial, first_feedback, History(), domain, instruction=instruction)
    assert first.changed and first.infeasible is None
    assert goal_of(first.problem_text, domain) == ["(isSliced carrot)", "(Served carrot plate2)"]
    assert init_of(first.problem_text, domain) == init_of(initial, domain)
    assert first.removed == (Atom("Served", ("carrot", "plate")),)
    assert first.added == (Atom("Served", ("carrot", "plate2")),)
    assert any(note.startswith("moved the goal (Served carrot plate) to (Served carrot plate2): the carrot (0.170 m) "
                               "does not fit the plate (0.144 m usable)") for note in first.notes)
    assert "tray: named by the instruction" in notes_of(first)

    history = History().appended(Proposal(problem_text=first.problem_text), first_feedback)
    second_feedback = too_big("serve_food", "b_bot", "carrot", "cutting_board", "plate2", obj="carrot",
                              location="plate2")
    second = revise_problem(initial, second_feedback, history, domain, instruction=instruction)
    # the plate was reported too small before: it is not chosen again
    assert goal_of(second.problem_text, domain) == ["(isSliced carrot)", "(Served carrot bowl)"]
    assert "plate: the carrot does not fit it" in notes_of(second)


def test_a_put_away_instruction_moves_the_goal(domain):
    initial = benchmark_problem("pick_and_place", 2)  # (At tomato bowl)
    feedback = too_big("place", "a_bot", "tomato", "bowl", obj="tomato", location="bowl", length=0.2)
    revision = revise_problem(initial, feedback, History(), domain, instruction="Put the tomato away.")
    assert goal_of(revision.problem_text, domain) == ["(At tomato plate)"]


def test_an_indefinite_location_stays_in_its_family(domain):
    """'on a plate' allows either plate, nothing else; when both are too small the task is infeasible."""
    initial = benchmark_problem("slice_and_serve", 2)
    instruction = "Slice the carrot and serve it on a plate."
    feedback = too_big("serve_food", "b_bot", "carrot", "cutting_board", "plate", obj="carrot", location="plate")
    first = revise_problem(initial, feedback, History(), domain, instruction=instruction)
    assert goal_of(first.problem_text, domain) == ["(isSliced carrot)", "(Served carrot plate2)"]
    history = History().appended(Proposal(problem_text=first.problem_text), feedback)
    second = revise_problem(initial, too_big("serve_food", "b_bot", "carrot", "cutting_board", "plate2",
                                             obj="carrot", location="plate2"), history, domain,
                            instruction=instruction)
    assert not second.changed and second.problem_text == first.problem_text
    assert second.infeasible is not None and "bowl: the instruction asks for a plate" in second.infeasible


def test_a_location_the_goal_does_not_ask_for_is_forbidden_to_every_arm(domain):
    """pick_obstacle_dual/01: the planner moves the tomato off the plate into the bowl, where it does not fit."""
    initial = benchmark_problem("pick_obstacle_dual", 1)
    feedback = too_big("place", "b_bot", "tomato", "bowl", obj="tomato", location="bowl", length=0.2)
    revision = revise_problem(initial, feedback, History(), domain, instruction="Put the apple on the plate.")
    assert revision.infeasible is None
    assert init_of(revision.problem_text, domain) - init_of(initial, domain) == {
        "(CanNotReach a_bot tomato bowl)", "(CanNotReach b_bot tomato bowl)",
    }
    assert goal_of(revision.problem_text, domain) == goal_of(initial, domain)
    assert "the goal does not ask for it there, so no arm may put it there" in notes_of(revision)


@pytest.mark.parametrize(
    "instruction, named, families",
    [
        ("Put the carrot on the second plate.", {"plate2"}, {"plate"}),
        ("Put the carrot on the plate.", {"plate"}, {"plate"}),
        ("Put the carrot on plate 2.", {"plate2"}, {"plate"}),
        ("Put the carrot on a plate.", set(), {"plate"}),
        ("Put the carrot in a bowl.", {"bowl"}, set()),  # the only bowl: "a bowl" is the bowl
        ("Put the apple on the cutting board.", {"cutting_board"}, set()),
        ("Put the carrot away.", set(), set()),
        ("Put the carrot somewhere other than the tray.", {"tray"}, set()),
    ],
)
def test_which_locations_an_instruction_names(instruction, named, families):
    locations = ["tray", "cutting_board", "knife_holder", "plate", "plate2", "bowl"]
    words = location_words(instruction, locations)
    assert words.named == named and words.families == families


# ------------------------------------------------------------------------------------ collisions, validation
def test_an_arm_arm_collision_adds_the_reach_fact_and_says_so(domain):
    initial = benchmark_problem("slice_food", 1)
    pair = ("a_bot_wrist_3_link", "b_bot_forearm_link")
    parts = (Part(robot="a_bot"), Part(robot="b_bot"))
    failure = Failure(("plan", "pick_1", "grasp", "compute ik"), "collision", "Collision", robot="a_bot",
                      collisions=(pair,), phase=Phase.GRASP, parts=parts)
    feedback = motion("pick", "a_bot", "cucumber", "tray", reason="collision", failures=[failure], collision=pair,
                      parts=parts)
    revision = revise_problem(initial, feedback, History(), domain)
    assert init_of(revision.problem_text, domain) - init_of(initial, domain) == {"(CanNotReach a_bot cucumber tray)"}
    note = next(note for note in revision.notes if note.startswith("added (CanNotReach a_bot cucumber tray)"))
    assert "(collision: an arm–arm collision, a_bot_wrist_3_link of a_bot hit b_bot_forearm_link of b_bot" in note


def test_a_wall_collision_blames_the_wall_s_location(domain):
    """serve_food would blame the destination first; the wall hit is the source's."""
    initial = benchmark_problem("slice_and_serve", 1)
    pair = ("b_bot_robotiq_85_left_finger_tip_link", "cutting_board_wall")
    feedback = motion("serve_food", "b_bot", "cucumber", "cutting_board", "bowl", reason="collision",
                      collision=pair, parts=(Part(robot="b_bot"), Part(location="cutting_board", wall=True)), step=7)
    revision = revise_problem(initial, feedback, History(), domain)
    assert init_of(revision.problem_text, domain) - init_of(initial, domain) == {
        "(CanNotReach b_bot cucumber cutting_board)"
    }
    notes = notes_of(revision)
    assert "serve_food hit the wall of the cutting_board: blaming the cutting_board first" in notes
    assert "b_bot_robotiq_85_left_finger_tip_link hit cutting_board_wall, the wall of the cutting_board" in notes


def test_a_wall_elsewhere_is_named_but_the_step_s_location_is_blamed(domain):
    initial = benchmark_problem("slice_food", 1)
    pair = ("cucumber", "bowl_wall")
    feedback = motion("place", "a_bot", "cucumber", "cutting_board", reason="collision", collision=pair,
                      parts=(Part(item="cucumber"), Part(location="bowl", wall=True)), step=2)
    revision = revise_problem(initial, feedback, History(), domain)
    assert init_of(revision.problem_text, domain) - init_of(initial, domain) == {
        "(CanNotReach a_bot cucumber cutting_board)"
    }
    notes = notes_of(revision)
    assert "the wall hit belongs to the bowl, where place does not act" in notes
    assert "cucumber hit bowl_wall, the wall of the bowl" in notes


def test_a_failed_revalidation_changes_nothing(domain):
    initial = benchmark_problem("slice_food", 1)
    violation = Failure(("plan", "pick_1", "transit"), "validation", "a_bot_forearm_link penetrates tray by 4 mm",
                        robot="a_bot")
    feedback = motion("pick", "a_bot", "cucumber", "tray", reason="validation", failures=[violation],
                      kind="validation")
    revision = revise_problem(initial, feedback, History(), domain)
    assert not revision.changed and revision.problem_text == initial
    assert revision.error is None and revision.infeasible is None
    notes = notes_of(revision)
    assert "dense re-check" in notes and "a_bot_forearm_link penetrates tray by 4 mm" in notes
    assert "a fault of the motion planner, not of the problem" in notes


# ------------------------------------------------------------------------------------ the rules interpreter
def carrot_scene() -> Scene:
    return Scene(
        name="fit_test",
        robots=(Robot("a_bot", Pose((0.0, -0.527, 0.75))), Robot("b_bot", Pose((0.0, 0.525, 0.75), 3.14159))),
        fixtures=(),
        locations=(
            Location("tray", "tray", (0.14, 0.0), (0.28, 0.4, 0.03), GREY),
            Location("cutting_board", "board", (-0.12, 0.035), (0.2, 0.3, 0.02), GREY),
            Location("plate", "plate", (0.3, 0.3), (0.16, 0.16, 0.02), GREY),
            Location("plate2", "plate", (0.3, -0.3), (0.24, 0.24, 0.02), GREY),
            Location("bowl", "bowl", (0.44, 0.0), (0.16, 0.16, 0.06), GREY),
        ),
        items=(Item("carrot", "food", "capsule", (0.17, 0.034, 0.034), GREY, Pose((0.14, -0.04, 0.8)), "tray"),),
    )


@pytest.fixture
def interpreter(domain) -> RulesInterpreter:
    return RulesInterpreter(domain, load_knowledge())


def test_the_interpreter_passes_its_instruction_and_reports_infeasibility(interpreter, domain):
    first = interpreter.initial("put the carrot in the bowl", Observation(scene=carrot_scene()), None)
    initial = first.problem_text
    feedback = too_big("place", "a_bot", "carrot", "bowl", obj="carrot", location="bowl")
    result = interpreter.revise(first.context, feedback, History())
    assert result.problem_text == initial
    assert result.error is None
    assert result.infeasible is not None and result.infeasible.startswith("the task cannot be done as instructed: the carrot "
                                                                           "(0.170 m) does not fit the bowl")


def test_the_interpreter_moves_a_goal_the_instruction_leaves_open(interpreter, domain):
    first = interpreter.initial("put the carrot on a plate", Observation(scene=carrot_scene()), None)
    initial = first.problem_text
    assert goal_of(initial, domain) == ["(At carrot plate)"]
    result = interpreter.revise(first.context, too_big("place", "a_bot", "carrot", "plate", obj="carrot", location="plate"),
                                History())
    assert result.error is None and result.infeasible is None
    assert goal_of(result.problem_text, domain) == ["(At carrot plate2)"]


def test_two_episodes_with_the_same_problem_keep_their_own_instructions(interpreter, domain):
    """The context travels with the episode: REVISE does not look episodes up by problem text, so
    an episode whose instruction leaves the plate open and one that names it stay apart."""
    named = interpreter.initial("put the carrot on the plate", Observation(scene=carrot_scene()), None)
    open_ = interpreter.initial("put the carrot on a plate", Observation(scene=carrot_scene()), None)
    assert named.problem_text == open_.problem_text
    feedback = too_big("place", "a_bot", "carrot", "plate", obj="carrot", location="plate")
    kept = interpreter.revise(named.context, feedback, History())
    moved = interpreter.revise(open_.context, feedback, History())
    assert kept.infeasible is not None and goal_of(kept.problem_text, domain) == ["(At carrot plate)"]
    assert moved.infeasible is None and goal_of(moved.problem_text, domain) != ["(At carrot plate)"]


# ------------------------------------------------------------------------------------ a taken location
def no_room(obj: str, location: str, occupants: tuple[str, ...], action: str = "place", step: int = 2) -> Feedback:
    failure = Failure(
        stage_path=("plan", f"{action}_{step}", "check fit"), kind="does_not_fit",
        comment=f"there is no room left for the {obj} in the {location}: it already holds the {', the '.join(occupants)}",
        robot="a_bot", objects=(obj, location), stage_type="CheckFit",
        details={"location": location, "occupied_by": list(occupants), "no_room": True},
    )
    return motion(action, "a_bot", obj, location, reason="does_not_fit", failures=[failure], step=step)


def test_a_place_into_a_location_the_problem_calls_free_adds_that_it_is_taken(domain):
    """A recorded wrong interpretation (the authors' kind): the plate's isNotFree is missing."""
    truth = benchmark_problem("pick_obstacle_dual", 1)  # the apple to the plate, which holds the tomato
    wrong = "\n".join(line for line in truth.splitlines() if line.strip() != "(isNotFree plate)")
    revision = revise_problem(wrong, no_room("apple", "plate", ("tomato",)), History(), domain,
                              instruction="Put the apple on the plate.")
    assert revision.infeasible is None and [str(a) for a in revision.added] == ["(isNotFree plate)"]
    assert init_of(revision.problem_text, domain) == init_of(truth, domain)  # the goal stays
    assert "the problem had the plate free" in notes_of(revision)
    # the problem already says the plate is taken: the instruction names the plate, so nothing can be done
    again = revise_problem(truth, no_room("apple", "plate", ("tomato",)), History(), domain,
                           instruction="Put the apple on the plate.")
    assert again.infeasible and not again.added
