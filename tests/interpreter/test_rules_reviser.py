"""The rules reviser: each kind of feedback becomes the exact fact added or removed, with notes."""

from __future__ import annotations

import pytest

from vilain_tamp.contract.failures import Failure, Phase
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History, Proposal
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.interpreter.rules.reviser import revise_problem
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic import Atom, load_domain, load_knowledge, validate_problem
from vilain_tamp.world.scene.types import Item, Location, Pose, Robot, Scene

GREY = (0.5, 0.5, 0.5, 1.0)


def scene() -> Scene:
    return Scene(
        name="revise_test",
        robots=(Robot("a_bot", Pose((0.0, -0.527, 0.75))), Robot("b_bot", Pose((0.0, 0.525, 0.75), 3.14159))),
        fixtures=(),
        locations=(
            Location("tray", "tray", (0.14, 0.0), (0.28, 0.4, 0.03), GREY),
            Location("cutting_board", "board", (-0.12, 0.035), (0.2, 0.3, 0.02), GREY),
            Location("knife_holder", "holder", (-0.3, 0.35), (0.1, 0.08, 0.06), GREY),
            Location("bowl", "bowl", (0.44, 0.0), (0.16, 0.16, 0.06), GREY),
        ),
        items=(
            Item("cucumber", "food", "capsule", (0.21, 0.045, 0.045), GREY, Pose((0.14, -0.04, 0.8)), "tray"),
            Item("knife", "tool", "box", (0.1, 0.022, 0.028), GREY, Pose((-0.3, 0.44, 0.8)), "knife_holder"),
        ),
    )


@pytest.fixture(scope="module")
def rules_domain():
    return load_domain()


@pytest.fixture
def interpreter(rules_domain) -> RulesInterpreter:
    return RulesInterpreter(rules_domain, load_knowledge())


@pytest.fixture
def initial(interpreter) -> str:
    return interpreter.initial(INSTRUCTION, Observation(scene=scene()), None).problem_text


INSTRUCTION = "slice the cucumber and serve it in the bowl"


def episode(interpreter, initial: str):
    """The episode's context for `initial`, as `initial()` returned it (`resume` rebuilds it)."""
    return interpreter.resume(INSTRUCTION, Observation(scene=scene()), None, initial)


def motion(action: str, robot: str, *objects: str, reason: str = "no_ik", failures=(), step: int = 4) -> Feedback:
    return Feedback(
        source="motion",
        kind="motion_failure",
        summary="",
        trace="",
        message=f"{robot} failed {action}",
        failures=list(failures),
        failed_step=step,
        failed_action=action,
        robot=robot,
        objects=tuple(objects),
        reason=reason,
    )


def planner(kind: str, issues=None) -> Feedback:
    details = {"issues": issues} if issues is not None else {}
    return Feedback("task_planner", kind, "", "", f"task planning failed: {kind}", details=details)


def reach_facts(text: str, domain) -> set[str]:
    report = validate_problem(text, domain, cross_check=False)
    assert report.valid, report.render()
    return {str(atom) for atom in report.problem.init if atom.predicate == "CanNotReach"}


# ------------------------------------------------------------------------------------ motion feedback
@pytest.mark.parametrize(
    "action, robot, objects, reason, fact",
    [
        ("pick", "a_bot", ("cucumber", "tray"), "no_ik", "(CanNotReach a_bot cucumber tray)"),
        ("place", "b_bot", ("cucumber", "cutting_board"), "collision", "(CanNotReach b_bot cucumber cutting_board)"),
        ("equip_tool", "a_bot", ("knife", "knife_holder", "cucumber"), "collision", "(CanNotReach a_bot knife knife_holder)"),
        ("unequip_tool", "a_bot", ("knife", "knife_holder"), "no_path", "(CanNotReach a_bot knife knife_holder)"),
        ("fixture", "b_bot", ("cucumber", "cutting_board"), "cartesian_incomplete", "(CanNotReach b_bot cucumber cutting_board)"),
        ("slice", "a_bot", ("knife", "cucumber", "cutting_board"), "skill_pose_infeasible", "(CanNotReach a_bot cucumber cutting_board)"),
    ],
)
def test_motion_failure_adds_the_reach_fact(interpreter, initial, rules_domain, action, robot, objects, reason, fact):
    result = interpreter.revise(episode(interpreter, initial), motion(action, robot, *objects, reason=reason), History())
    assert result.error is None
    assert reach_facts(result.problem_text, rules_domain) == {fact}
    assert any(note.startswith(f"added {fact}") and reason in note for note in result.notes)


def serve_failure(stage: str, kind: str = "no_ik") -> Failure:
    """A failure inside `stage` of serve_food, in the phase the motion level gives that stage."""
    phase = Phase.GRASP if stage.startswith("grasp_") else Phase.PLACE
    return Failure(("plan", "serve_food_7", stage, "compute ik"), kind, "no IK solution", robot="b_bot",
                   stage_type="ComputeIK", phase=phase)


def test_serve_food_blames_the_source_when_grasping_failed(interpreter, initial, rules_domain):
    feedback = motion("serve_food", "b_bot", "cucumber", "cutting_board", "bowl",
                      failures=[serve_failure("grasp_serve_food_7")], step=7)
    result = interpreter.revise(episode(interpreter, initial), feedback, History())
    assert reach_facts(result.problem_text, rules_domain) == {"(CanNotReach b_bot cucumber cutting_board)"}
    assert any("grasping phase (stage 'plan/serve_food_7/grasp_serve_food_7/compute ik')" in note for note in result.notes)


def test_serve_food_blames_the_destination_when_placing_failed(interpreter, initial, rules_domain):
    failures = [serve_failure("grasp_serve_food_7", "collision"), serve_failure("place_serve_food_7")]
    result = interpreter.revise(episode(interpreter, initial), motion("serve_food", "b_bot", "cucumber", "cutting_board", "bowl",
                                                failures=failures, step=7), History())
    assert reach_facts(result.problem_text, rules_domain) == {"(CanNotReach b_bot cucumber bowl)"}
    assert any("placing phase" in note for note in result.notes)


def test_serve_food_defaults_to_the_destination(interpreter, initial, rules_domain):
    result = interpreter.revise(episode(interpreter, initial), motion("serve_food", "b_bot", "cucumber", "cutting_board", "bowl"), History())
    assert reach_facts(result.problem_text, rules_domain) == {"(CanNotReach b_bot cucumber bowl)"}
    assert any("do not show which phase" in note for note in result.notes)


def test_clean_up_has_no_location_and_adds_nothing(interpreter, initial):
    result = interpreter.revise(episode(interpreter, initial), motion("clean_up", "b_bot", "cucumber", reason="collision"), History())
    assert result.problem_text == initial
    assert any("clean_up acts at no location" in note for note in result.notes)
    assert any("identical to the previous one" in note for note in result.notes)


def test_a_failure_that_is_not_about_reach_adds_nothing(interpreter, initial):
    result = interpreter.revise(episode(interpreter, initial), motion("place", "a_bot", "cucumber", "bowl", reason="no_place_pose"), History())
    assert result.problem_text == initial
    assert any("not a reachability failure" in note for note in result.notes)


def test_a_repeated_failure_tries_the_next_fact(interpreter, initial, rules_domain):
    feedback = motion("serve_food", "b_bot", "cucumber", "cutting_board", "bowl")
    first = interpreter.revise(episode(interpreter, initial), feedback, History())
    history = History().appended(first, feedback)
    second = interpreter.revise(episode(interpreter, initial), feedback, history)
    assert reach_facts(second.problem_text, rules_domain) == {
        "(CanNotReach b_bot cucumber bowl)",
        "(CanNotReach b_bot cucumber cutting_board)",
    }
    assert any("(CanNotReach b_bot cucumber bowl) is already in the problem" in note for note in second.notes)
    third = interpreter.revise(episode(interpreter, initial), feedback, history.appended(second, feedback))
    assert third.problem_text == second.problem_text
    assert any("nothing is added" in note for note in third.notes)


def test_revision_loop_never_adds_the_same_fact_twice(interpreter, initial, rules_domain):
    """Algorithm 1 with a motion level that keeps failing the same way."""
    feedback = motion("equip_tool", "a_bot", "knife", "knife_holder", "cucumber", reason="collision")
    history = History()
    problems = []
    for _ in range(3):
        revised = interpreter.revise(episode(interpreter, initial), feedback, history)
        problems.append(revised.problem_text)
        history = history.appended(revised, feedback)
    assert problems[0].count("(CanNotReach a_bot knife knife_holder)") == 1
    assert problems[1] == problems[0] and problems[2] == problems[0]
    assert reach_facts(problems[2], rules_domain) == {"(CanNotReach a_bot knife knife_holder)"}
    assert any("already in the problem: the same failure repeated" in note for note in interpreter.revise(
        episode(interpreter, initial), feedback, history).notes)


def test_a_robot_the_problem_does_not_have(interpreter, initial):
    result = interpreter.revise(episode(interpreter, initial), motion("pick", "c_bot", "cucumber", "tray"), History())
    assert result.problem_text == initial
    assert any("names no robot of the problem" in note for note in result.notes)


# ------------------------------------------------------------------------------------ task planner
BROKEN = """(define (problem broken)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray bowl - location
    cucumber - food
  )
  (:init
    (At cucumber tray)
    (isNotFree tray)
    (HandEmtpy a_bot)
    (HandEmpty b_bot)
    (CanNotReach a_bot cucumber)
    (At melon bowl)
    (At cucumbr tray)
  )
  (:goal (and (isSliced cucumber) (not (Grasping a_bot zucchini))))
)
"""


def test_invalid_problem_applies_the_suggestions(rules_domain):
    issues = [issue.to_dict() for issue in validate_problem(BROKEN, rules_domain, cross_check=False).issues]
    assert {issue["kind"] for issue in issues} == {"unknown_predicate", "wrong_arity", "unknown_object"}
    revision = revise_problem(BROKEN, planner("invalid_problem", issues), History(), rules_domain)
    assert revision.error is None and revision.changed
    report = validate_problem(revision.problem_text, rules_domain, cross_check=False)
    assert report.valid, report.render()
    assert sorted(str(atom) for atom in report.problem.init) == [
        "(At cucumber tray)", "(HandEmpty a_bot)", "(HandEmpty b_bot)", "(isNotFree tray)",
    ]
    assert [str(literal) for literal in report.problem.goal] == ["(isSliced cucumber)"]
    notes = "\n".join(revision.notes)
    assert "replaced 'HandEmtpy' by 'HandEmpty' at 11:6" in notes
    assert "replaced 'cucumbr' by 'cucumber' at 15:9" in notes
    assert "removed (CanNotReach a_bot cucumber) from :init (13:5)" in notes
    assert "removed (At melon bowl) from :init (14:9): 'melon' is not an object" in notes
    assert "removed (not (Grasping a_bot zucchini)) from :goal" in notes


def test_invalid_problem_in_the_history_is_the_one_fixed(interpreter, initial, rules_domain):
    broken = initial.replace("(HandEmpty a_bot)", "(handempty a_bot a_bot)").replace("(At cucumber tray)",
                                                                                    "(Att cucumber tray)")
    issues = [issue.to_dict() for issue in validate_problem(broken, rules_domain, cross_check=False).issues]
    feedback = planner("invalid_problem", issues)
    result = interpreter.revise(episode(interpreter, initial), feedback, History().appended(Proposal(problem_text=broken), motion("pick", "a_bot", "cucumber", "tray")))
    # 'Att' is renamed; the arity error of HandEmpty has no rule and stays, so the result is still invalid.
    assert "(At cucumber tray)" in result.problem_text
    assert result.error is not None and "wrong_arity" in result.error
    assert any(note.startswith("not fixed") and "HandEmpty" in note for note in result.notes)


def test_unsolvable_after_adding_a_fact_removes_it(interpreter, initial, rules_domain):
    motion_feedback = motion("pick", "a_bot", "cucumber", "tray")
    added = interpreter.revise(episode(interpreter, initial), motion_feedback, History())
    history = History().appended(added, motion_feedback)
    result = interpreter.revise(episode(interpreter, initial), planner("unsolvable"), history)
    assert reach_facts(result.problem_text, rules_domain) == set()
    assert any(
        note.startswith("removed (CanNotReach a_bot cucumber tray): the problem became unsolvable after revision 1")
        for note in result.notes
    )
    # The same motion failure again: the withdrawn fact is not added back.
    history = history.appended(result, planner("unsolvable"))
    again = interpreter.revise(episode(interpreter, initial), motion_feedback, history)
    assert reach_facts(again.problem_text, rules_domain) == set()
    assert any("was withdrawn earlier" in note for note in again.notes)


def test_unsolvable_initial_problem_has_nothing_to_undo(interpreter, initial):
    result = interpreter.revise(episode(interpreter, initial), planner("unsolvable"), History())
    assert result.problem_text == initial
    assert any("nothing to undo" in note for note in result.notes)


def test_timeout_changes_nothing(interpreter, initial):
    result = interpreter.revise(episode(interpreter, initial), planner("timeout"), History())
    assert result.problem_text == initial and result.error is None
    assert any("ran out of time" in note for note in result.notes)


# ------------------------------------------------------------------------------------ grounding
def with_melon(text: str) -> str:
    return (
        text.replace("    cucumber - food", "    cucumber melon - food")
        .replace("(At cucumber tray)", "(At cucumber tray)\n    (At melon bowl)\n    (isNotFree bowl)")
        .replace("(Served cucumber bowl)", "(Served cucumber bowl)\n    (isSliced melon)")
    )


def test_unknown_object_is_dropped_with_its_facts(interpreter, initial, rules_domain):
    latest = with_melon(initial)
    assert validate_problem(latest, rules_domain, cross_check=False).valid
    feedback = Feedback("grounding", "unknown_object", "", "", "melon is not in the scene",
                        details={"unknown_objects": ["melon"]})
    result = interpreter.revise(episode(interpreter, initial), feedback, History().appended(Proposal(problem_text=latest), planner("timeout")))
    report = validate_problem(result.problem_text, rules_domain, cross_check=False)
    assert report.valid
    assert "melon" not in report.problem.objects
    assert "melon" not in result.problem_text
    assert Atom("isNotFree", ("bowl",)) in report.problem.init  # facts without the object stay
    notes = "\n".join(result.notes)
    assert "dropped object melon" in notes
    assert "removed (At melon bowl) from the initial state" in notes
    assert "removed (isSliced melon) from the goal" in notes


def test_unknown_object_of_a_step_is_told_apart_by_the_scene(interpreter, initial, rules_domain):
    latest = with_melon(initial)
    feedback = motion("pick", "a_bot", "melon", "bowl", reason="unknown_object")
    result = interpreter.revise(episode(interpreter, initial), feedback, History().appended(Proposal(problem_text=latest), planner("timeout")))
    problem = validate_problem(result.problem_text, rules_domain, cross_check=False).problem
    assert "melon" not in problem.objects and "bowl" in problem.objects


def test_a_place_picked_by_side_or_content_keeps_its_whole_family_named() -> None:
    """"the plate on the right" is plate2 to the reader; the word check cannot tell which, so no
    plate may be swapped for another when a food does not fit."""
    from vilain_tamp.interpreter.rules.revision.wording import location_words

    locations = ["tray", "plate", "plate2", "bowl"]
    for instruction in ("Put the apple on the plate on the right.", "Put the apple on the left plate.",
                        "Put the apple on the plate with the tomato."):
        assert {"plate", "plate2"} <= location_words(instruction, locations).named, instruction
    assert location_words("Put the apple on a plate.", locations).families == {"plate"}
