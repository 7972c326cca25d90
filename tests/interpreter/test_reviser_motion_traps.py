"""The rules reviser on the motion-level traps other than reach: a transit with no path, and the two
roles of slicing colliding (the cut meets the arm holding the food down, or the hold meets the
other arm).

The feedback is real: `records/*.json` hold what the motion planner reported for the scenes their
`about` and `scene` describe (the ground-truth problem, the plan and the feedback, its failures kept
once per stage, kind and first colliding pair). The revised problems go through the real Fast
Downward.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from vilain_tamp.contract.failures import Failure, Part, Phase
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History
from vilain_tamp.interpreter.rules.reviser import revise_problem
from vilain_tamp.symbolic import validate_problem
from vilain_tamp.symbolic.planner import plan

RECORDS = Path(__file__).parent / "records"
A_BOT_TAKES_THE_KNIFE = "    (CanNotReach a_bot knife knife_holder)\n"


def record(name: str) -> tuple[dict, Feedback]:
    data = json.loads((RECORDS / f"{name}.json").read_text())
    return data, Feedback.from_dict(data["feedback"])


def init_of(text: str, domain) -> set[str]:
    report = validate_problem(text, domain, cross_check=False)
    assert report.valid, report.render()
    return {str(atom) for atom in report.problem.init}


def planned(text: str, domain) -> list[str]:
    result = plan(domain, text)
    assert result.solved, result.status
    return [f"({step.action} {' '.join(step.args)})".lower() for step in result.steps]


# ------------------------------------------------------------------------------------ no path
def test_a_transit_without_a_path_blames_the_arm_that_moved(domain):
    data, feedback = record("transit_no_path")
    assert (feedback.reason, feedback.failed_action, feedback.robot) == ("no_path", "pick", "a_bot")
    revision = revise_problem(data["problem"], feedback, History(), domain, instruction=data["instruction"])
    assert init_of(revision.problem_text, domain) - init_of(data["problem"], domain) == {"(CanNotReach a_bot apple tray)"}
    note = next(note for note in revision.notes if note.startswith("added (CanNotReach a_bot apple tray)"))
    assert "(no_path: no collision-free transit of a_bot was found; its straight paths hit wall_l)" in note
    steps = planned(revision.problem_text, domain)
    assert steps and all(step.split()[1] == "b_bot" for step in steps)


# ------------------------------------------------------------------------------------ the roles of slicing
def test_a_cut_that_meets_the_holding_arm_swaps_the_arms_roles(domain):
    data, feedback = record("slice_hits_holder")
    assert (feedback.reason, feedback.failed_action, feedback.robot) == ("skill_pose_infeasible", "slice", "b_bot")
    a, b = feedback.collision
    assert {a[:5], b[:5]} == {"a_bot", "b_bot"}
    problem = data["problem"].replace(A_BOT_TAKES_THE_KNIFE, "")  # the same kitchen, were the knife within a_bot's reach
    assert problem != data["problem"]
    revision = revise_problem(problem, feedback, History(), domain, instruction=data["instruction"])
    assert [str(atom) for atom in revision.added] == ["(CanNotReach b_bot knife knife_holder)"]
    assert "(CanNotReach b_bot apple cutting_board)" not in init_of(revision.problem_text, domain)
    note = next(note for note in revision.notes if note.startswith("added (CanNotReach b_bot knife knife_holder)"))
    assert "an arm–arm collision" in note and "the arms swap roles" in note
    assert planned(revision.problem_text, domain) == [
        "(fixture b_bot apple cutting_board)",
        "(equip_tool a_bot knife knife_holder apple)",
        "(slice a_bot knife apple cutting_board)",
    ]


def test_a_cut_that_meets_the_holding_arm_changes_nothing_when_the_arms_cannot_swap(domain):
    """The benchmark kitchen: the knife holder is out of a_bot's reach, so b_bot must cut."""
    data, feedback = record("slice_hits_holder")
    assert A_BOT_TAKES_THE_KNIFE in data["problem"]
    revision = revise_problem(data["problem"], feedback, History(), domain, instruction=data["instruction"])
    assert not revision.changed and not revision.added and revision.problem_text == data["problem"]
    assert revision.error is None and revision.infeasible is None
    notes = "\n".join(revision.notes)
    assert "(CanNotReach a_bot knife knife_holder) says a_bot cannot take the knife" in notes
    assert "no other assignment of the arms" in notes


def test_the_knife_meeting_the_holding_arm_is_a_collision_of_the_two_arms(domain):
    data, feedback = record("slice_hits_holder")
    hit = next(f for f in feedback.failures if f.collisions and "knife" in f.collisions[0])
    pair = hit.collisions[0]
    assert pair == ("a_bot_gripper_base_link", "knife")
    problem = data["problem"].replace(A_BOT_TAKES_THE_KNIFE, "")
    revision = revise_problem(problem, replace(feedback, collision=pair, parts=hit.parts), History(), domain)
    assert [str(atom) for atom in revision.added] == ["(CanNotReach b_bot knife knife_holder)"]
    assert any("a_bot_gripper_base_link of a_bot hit knife held by b_bot" in note for note in revision.notes)


def test_a_cut_that_meets_something_else_still_blames_the_cut(domain):
    """Only the other arm makes it a matter of roles; the block beside the board is the slice's own reach."""
    data, feedback = record("slice_hits_holder")
    hit = next(f for f in feedback.failures if f.collisions and "block" in f.collisions[0])
    revision = revise_problem(data["problem"], replace(feedback, collision=hit.collisions[0], parts=hit.parts),
                              History(), domain)
    assert [str(atom) for atom in revision.added] == ["(CanNotReach b_bot apple cutting_board)"]


def _hold_hits(other_link: str) -> Feedback:
    """A fixture whose approach runs into the other arm, as a MoveCartesian stage records it."""
    pair = ("a_bot_gripper_base_link", other_link)
    parts = (Part(robot="a_bot"), Part(robot=other_link[:5]))  # what the motion level says the two bodies are
    failure = Failure(("plan", "fixture_1", "approach object"), "cartesian_incomplete",
                      "straight-line motion stopped at 40% (3.2 of 8.0 cm): Collision between "
                      f"'a_bot_gripper_base_link' and '{other_link}'", robot="a_bot", objects=("apple", "cutting_board"),
                      collisions=(pair,), stage_type="MoveRelative", details={"fraction": 0.4}, phase=Phase.APPROACH,
                      parts=parts)
    return Feedback("motion", "motion_failure", "", "", "a_bot failed to fixture the apple on the cutting_board.",
                    failures=[failure], failed_step=1, failed_action="fixture", robot="a_bot",
                    objects=("apple", "cutting_board"), reason="cartesian_incomplete", collision=pair, parts=parts)


def test_a_hold_that_meets_the_other_arm_gives_the_hold_to_that_arm(domain):
    data, _ = record("slice_hits_holder")
    problem = data["problem"].replace(A_BOT_TAKES_THE_KNIFE, "")
    revision = revise_problem(problem, _hold_hits("b_bot_wrist_3_link"), History(), domain)
    assert [str(atom) for atom in revision.added] == ["(CanNotReach b_bot knife knife_holder)"]
    assert any("the arms swap roles: b_bot is taken not to take the knife" in note for note in revision.notes)
    assert planned(revision.problem_text, domain) == [
        "(fixture b_bot apple cutting_board)",
        "(equip_tool a_bot knife knife_holder apple)",
        "(slice a_bot knife apple cutting_board)",
    ]


def test_a_hold_that_meets_the_other_arm_changes_nothing_when_the_holder_cannot_cut(domain):
    data, _ = record("slice_hits_holder")
    revision = revise_problem(data["problem"], _hold_hits("b_bot_wrist_3_link"), History(), domain)
    assert not revision.changed and not revision.added
    assert any("(CanNotReach a_bot knife knife_holder) says a_bot cannot take the knife" in note
               for note in revision.notes)


@pytest.mark.parametrize("name", ["transit_no_path", "slice_hits_holder"])
def test_the_records_name_their_scene(name):
    data, feedback = record(name)
    assert data["about"] and data["scene"]["foods"] and feedback.source == "motion"
    assert data["plan"] and feedback.failed_step is not None and feedback.failed_step <= len(data["plan"])
