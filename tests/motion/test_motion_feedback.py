"""Feedback rendering (motion/feedback.py): from stored failure records to the three levels.

The records are made directly, each by a stage of a real container tree (`ActionContainer`s in a
`Task`, searched by `plan_stages`), so what is rendered is what a planned tree would hold: (a) the
summary of the stages that failed completely, (b) the plan's trace with `[FAILURE]` on the failed
step, (c) the message naming the action, the arm, the objects and the reason.
"""

from __future__ import annotations

import json

import pytest

from vilain_tamp.contract.failures import STAGE_FAILURE_KINDS as FAILURE_KINDS, Failure
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.motion.containers import ActionContainer, StepRef, Task
from vilain_tamp.motion.core import FunctionStage, InterfaceState, Outcome
from vilain_tamp.motion.feedback import choose_reason, motion_feedback, validation_feedback
from vilain_tamp.motion.planning import plan_stages

STEPS = [StepRef(1, "pick", ("a_bot", "apple", "tray")), StepRef(2, "place", ("a_bot", "apple", "plate"))]
PAIR = ("a_bot_left_inner_finger", "plate_wall")

#: one record per kind, with the fields a stage of that kind fills in
RECORDS = {
    "no_grasp": dict(comment="no candidate pose for apple plate", objects=("apple", "plate")),
    "no_place_pose": dict(comment="no candidate pose for apple plate", objects=("apple", "plate")),
    "no_ik": dict(comment="no IK solution for a_bot at the pose for apple plate (at (+0.42, -0.22))",
                  objects=("apple", "plate")),
    "collision": dict(comment=f"Collision between '{PAIR[0]}' and '{PAIR[1]}'", collisions=(PAIR,)),
    "cartesian_incomplete": dict(comment="straight-line motion stopped at 40% (4.0 of 10.0 cm): Collision",
                                 collisions=(PAIR,), details={"fraction": 0.4}),
    "no_path": dict(comment="RRT-Connect found no collision-free path for a_bot within 20000 validity checks"),
    "skill_pose_infeasible": dict(comment="start pose out of reach of a_bot (cut at +0.30 length)"),
    "unknown_object": dict(comment="the scene has no object named 'plate'"),
    "precondition": dict(comment="cannot release object: 'apple' is not held"),
    "state_mismatch": dict(comment="the step 'place a_bot apple plate' contradicts the world: a_bot does not hold the apple",
                           objects=("apple",), details={"object": "apple", "expected": "held by a_bot", "actual": "on tray"}),
    "does_not_fit": dict(comment="the apple (0.300 x 0.300 m) does not fit in the plate (usable 0.200 m across)",
                         objects=("apple", "plate"), details={"location": "plate"}),
    "slides_off": dict(comment="the apple slides off the plate", objects=("apple", "plate"), location="plate",
                       details={"location": "plate"}),
    "rests_on_rim": dict(comment="the apple rests on the rim of the bowl", objects=("apple", "bowl"), location="bowl",
                         details={"location": "bowl"}),
    "falls_out": dict(comment="the apple falls out of the tray", objects=("apple", "tray"), location="tray",
                      details={"location": "tray"}),
    "not_at_rest": dict(comment="the apple does not come to rest on the plate within 0.6 s", objects=("apple", "plate"),
                        location="plate", details={"location": "plate"}),
    "no_room": dict(comment="no room in the bowl beside the carrot slices: the apple falls onto the table",
                    objects=("apple", "bowl"), location="bowl", details={"location": "bowl", "occupied_by": ["carrot"]}),
    "validation": dict(comment="Collision between 'apple' and 'plate_wall' in the replay", collisions=(("apple", "plate_wall"),)),
    "budget": dict(comment="time budget exhausted"),
}


def failing(name, records, type_name="MoveRelative"):
    """A stage that records `records` (kind, fields) and yields nothing."""
    def fn(stage, state, ctx):
        for kind, fields in records:
            fields = dict(fields)
            stage.fail(kind, fields.pop("comment"), **{"robot": "a_bot", **fields})
        yield from ()
    return FunctionStage(name, fn, type_name=type_name)


def passing(name="stay"):
    return FunctionStage(name, lambda stage, state, ctx: iter([Outcome(state)]), type_name="CurrentState")


def planned(*records, name="lower object", type_name="MoveRelative", budget_note=None):
    """A two-step plan whose place fails in stage `name` with `records`; its feedback."""
    root = Task("plan", [ActionContainer(STEPS[0], [passing()], "Pick"),
                         ActionContainer(STEPS[1], [passing("check arguments"), failing(name, records, type_name)],
                                         "Place")])
    result = plan_stages(root, InterfaceState(world=None))
    assert not result.success
    return motion_feedback(root, STEPS, budget_note)


def test_every_failure_kind_has_a_record_here():
    assert set(RECORDS) == set(FAILURE_KINDS)


# ====================================================================== the three levels, per kind
@pytest.mark.parametrize("kind", FAILURE_KINDS)
def test_each_kind_renders_all_three_levels_naming_the_action_arm_and_objects(kind):
    fb = planned((kind, RECORDS[kind]))
    assert fb.source == "motion" and fb.kind == "motion_failure"
    assert fb.reason == kind and fb.failed_step == 2 and fb.failed_action == "place"
    assert fb.robot == "a_bot" and fb.objects == ("apple", "plate")
    # (a) the summary: the failed action, the stage that failed completely, its comment and counts
    assert fb.summary.splitlines()[:2] == ["Summary of stages with complete failures:", "place_2 (Place)"]
    assert "-> lower object (MoveRelative) [1 attempt, 1 failed]" in fb.summary
    assert "Failure comments: " + RECORDS[kind]["comment"] in fb.summary
    assert "pick_1" not in fb.summary and "check arguments" not in fb.summary  # stages that succeeded are left out
    # (b) the trace: the plan, the failed step marked
    assert fb.trace.splitlines() == [" 1) pick a_bot apple tray", " 2) place a_bot apple plate [FAILURE]"]
    # (c) the message: the action, the arm, the objects, then the reason
    lines = fb.message.splitlines()
    assert lines[:2] == ["Motion planning has failed.", "Motion failed during the 'place' action."]
    assert lines[2].startswith("During motion planning, a_bot failed to")
    assert all(word in lines[2] for word in ("a_bot", "apple", "plate"))
    assert lines[3].startswith("From the motion planner feedback, the reason for the action failure is because ")
    assert fb.render().split("\n\n") == ["--- Failure Comments ---\n" + fb.summary, "--- Task Execution Trace ---\n" + fb.trace,
                                         "--- Failure Message ---\n" + fb.message]


REASONS = {
    "no_ik": "a_bot cannot reach the apple at the plate: no inverse kinematics solution exists for any candidate pose",
    "collision": f"there is a collision between {PAIR[0]} and {PAIR[1]}",
    "cartesian_incomplete": "the straight-line motion of a_bot could not be completed "
                            f"({RECORDS['cartesian_incomplete']['comment']})",
    "no_path": f"no collision-free path was found for a_bot ({RECORDS['no_path']['comment']})",
    "skill_pose_infeasible": "the start or end pose of the learned skill is infeasible for a_bot "
                             f"({RECORDS['skill_pose_infeasible']['comment']})",
    "state_mismatch": "the action's arguments contradict the world: a_bot does not hold the apple "
                      "(the problem assumes 'held by a_bot', the world has 'on tray')",
    **{kind: RECORDS[kind]["comment"] + "; another location must be used"
       for kind in ("does_not_fit", "slides_off", "rests_on_rim", "falls_out", "not_at_rest", "no_room")},
    "precondition": RECORDS["precondition"]["comment"],
}


@pytest.mark.parametrize("kind", sorted(REASONS))
def test_the_reason_sentence_of_each_kind(kind):
    fb = planned((kind, RECORDS[kind]))
    assert fb.message.splitlines()[3].endswith("because " + REASONS[kind] + ".")


def test_a_scene_change_collision_says_when_it_happened():
    fb = planned(("collision", RECORDS["collision"]), name="release object", type_name="ModifyPlanningScene")
    assert fb.message.splitlines()[3].endswith(f"between {PAIR[0]} and {PAIR[1]} when release object.")
    assert fb.collision == PAIR


def test_the_arm_named_by_the_reason_wins_over_the_steps_arm():
    fb = planned(("collision", {**RECORDS["collision"], "robot": "b_bot"}))
    assert fb.robot == "b_bot" and fb.step_robot == "a_bot"


def test_a_budget_stop_is_said_and_kept():
    fb = planned(("no_ik", RECORDS["no_ik"]), budget_note="time budget exhausted")
    assert fb.message.splitlines()[-1] == "The search stopped early: time budget exhausted."
    assert fb.budget_exhausted == "time budget exhausted"


def test_repeated_comments_are_counted_and_many_are_cut_short():
    records = [("no_ik", RECORDS["no_ik"])] * 3 + [("collision", {"comment": f"Collision {i}", "collisions": (PAIR,)})
                                                   for i in range(5)]
    fb = planned(*records)
    assert "[1 attempt, 8 failed]" in fb.summary
    expected = f"{RECORDS['no_ik']['comment']} (x3); Collision 0; Collision 1; Collision 2; and 2 other comments"
    assert "Failure comments: " + expected in fb.summary


def test_the_failed_step_is_the_furthest_the_search_reached():
    steps = [StepRef(1, "fixture", ("a_bot", "apple", "cutting_board")),
             StepRef(2, "equip_tool", ("b_bot", "knife", "knife_holder", "apple")),
             StepRef(3, "slice", ("b_bot", "knife", "apple", "cutting_board"))]

    def holds(stage, state, ctx):
        for hold in (0, 1):
            yield Outcome(state.with_properties(hold=hold))

    def grasp(stage, state, ctx):
        if state.properties["hold"] == 1:
            yield Outcome(state)
        else:
            stage.fail("no_ik", "no IK solution for b_bot", robot="b_bot", objects=("knife", "knife_holder"))

    root = Task("plan", [ActionContainer(steps[0], [FunctionStage("holds", holds)], "Fixture"),
                         ActionContainer(steps[1], [FunctionStage("grasp", grasp)], "Pick"),
                         ActionContainer(steps[2], [failing("slice poses", [("skill_pose_infeasible",
                                                                             RECORDS["skill_pose_infeasible"])], "SkillPoses")],
                                         "Slice")])
    assert not plan_stages(root, InterfaceState(world=None)).success
    fb = motion_feedback(root, steps)
    assert fb.failed_step == 3 and fb.failed_action == "slice" and fb.reason == "skill_pose_infeasible"
    assert fb.trace.splitlines()[2].endswith("[FAILURE]") and "[FAILURE]" not in fb.trace.splitlines()[1]
    assert fb.objects == ("knife", "apple", "cutting_board")
    assert [f.kind for f in fb.failures] == ["skill_pose_infeasible"]  # the failures of step 2 are not step 3's


def test_a_plan_without_actions_says_so():
    fb = motion_feedback(Task("plan", []), [])
    assert fb.failed_step is None and "the plan has no actions" in fb.message


# ====================================================================== which failure is the reason
def record(kind, pair=None, robot="a_bot"):
    return Failure(("plan", "place_2", "stage"), kind, f"{kind} comment", robot=robot,
                   collisions=(pair,) if pair else ())


def test_choose_reason_ranks_contradictions_then_paths_then_collisions_then_frequency():
    other = ("a_bot_wrist_3_link", "b_bot_wrist_3_link")
    assert choose_reason([]) is None
    assert choose_reason([record("collision", PAIR), record("no_ik"), record("state_mismatch")]).kind == "state_mismatch"
    assert choose_reason([record("collision", PAIR), record("does_not_fit")]).kind == "does_not_fit"
    assert choose_reason([record("collision", PAIR), record("no_path")]).kind == "no_path"
    assert choose_reason([record("no_ik"), record("no_ik"), record("collision", PAIR)]).kind == "collision"
    most = choose_reason([record("collision", PAIR), record("collision", other), record("collision", other)])
    assert most.collisions == (other,)  # the most frequent first pair
    assert choose_reason([record("budget"), record("budget"), record("cartesian_incomplete")]).kind == "cartesian_incomplete"
    assert choose_reason([record("no_ik"), record("cartesian_incomplete"), record("no_ik")]).kind == "no_ik"
    assert choose_reason([record("budget")]).kind == "budget"


def test_no_path_names_the_pair_its_straight_tries_met():
    fb = planned(("collision", RECORDS["collision"]), ("no_path", RECORDS["no_path"]))
    assert fb.reason == "no_path" and fb.collision == PAIR
    assert fb.message.splitlines()[3].endswith(f"; the straight paths collide between {PAIR[0]} and {PAIR[1]}.")


# ====================================================================== determinism and records
def test_rendering_is_deterministic():
    records = [(kind, RECORDS[kind]) for kind in FAILURE_KINDS]
    one, two = planned(*records), planned(*records)
    assert one.to_dict() == two.to_dict() and one.render() == two.render()


def test_feedback_and_its_failures_round_trip_through_json():
    fb = planned(*[(kind, RECORDS[kind]) for kind in FAILURE_KINDS], budget_note="attempt limit reached")
    data = json.loads(json.dumps(fb.to_dict()))
    again = Feedback.from_dict(data)
    assert again == fb and again.to_dict() == fb.to_dict() and again.render() == fb.render()
    for before, after in zip(fb.failures, again.failures):
        assert after == before and after.to_dict() == before.to_dict()
        assert isinstance(after.collisions, tuple) and all(isinstance(pair, tuple) for pair in after.collisions)
    assert Failure.from_dict(json.loads(json.dumps(fb.failures[0].to_dict()))) == fb.failures[0]


# ====================================================================== the replay's feedback
def test_validation_feedback_names_the_step_and_the_first_violation():
    first = Failure(("plan", "place_2", "lower object"), "validation", "Collision between 'apple' and 'plate_wall' at 40%",
                    robot="a_bot", collisions=(("apple", "plate_wall"),), stage_type="Replay")
    second = Failure(("plan", "place_2", "retreat"), "validation", "jump of 0.4 rad", robot="a_bot", stage_type="Replay")
    fb = validation_feedback([first, second], STEPS)
    assert fb.kind == "validation" and fb.reason == "validation" and fb.failed_step == 2 and fb.failed_action == "place"
    assert fb.robot == "a_bot" and fb.objects == ("apple", "plate") and fb.collision == ("apple", "plate_wall")
    assert fb.message.splitlines() == [
        "Motion planning has failed.",
        "The re-validation of the finished solution found a violation in the 'place' action (step 2): "
        "Collision between 'apple' and 'plate_wall' at 40%.",
        "(1 more violation found.)"]
    assert fb.trace.splitlines()[1].endswith("[FAILURE]") and fb.summary == ""
    assert Feedback.from_dict(json.loads(json.dumps(fb.to_dict()))) == fb


# ====================================================================== the moment stored with the failures
def test_the_feedback_stores_the_world_each_decisive_stage_started_from_once(start):
    """Pick moves the arm; place's two alternatives both fail from the world pick left (one
    stored moment, named by all their failures); a stage that failed on some tries only (inside
    a fallback that then found a way) stores none, and nothing is planned to store them."""
    from vilain_tamp.motion.containers import Alternatives, Fallbacks
    from vilain_tamp.motion.feedback import decisive_stages, stage_input
    from vilain_tamp.motion.planning import searches_started

    moved = start.with_joints("a_bot", [0.3, -1.7, 1.9, -1.6, -1.5, 0.2])
    pick = FunctionStage("grasp", lambda stage, state, ctx: iter([Outcome(state.with_world(moved))]))
    tried = Fallbacks("check", [failing("first try", [("no_grasp", RECORDS["no_grasp"])]), passing()])
    place = Alternatives("place", [failing("lower object", [("collision", RECORDS["collision"])] * 2),
                                   failing("compute ik", [("no_ik", RECORDS["no_ik"])], "ComputeIK")])
    root = Task("plan", [ActionContainer(STEPS[0], [pick], "Pick"), ActionContainer(STEPS[1], [tried, place], "Place")])
    assert not plan_stages(root, InterfaceState(start)).success
    searches = searches_started()
    fb = motion_feedback(root, STEPS, start=start)
    assert searches_started() == searches
    assert fb.moments == (moved.snapshot(),) and fb.moments != (start.snapshot(),)
    stored = {"/".join(f.stage_path): f.moment for f in fb.failures}
    assert stored == {"plan/place_2/check/first try": None, "plan/place_2/place/lower object": 0,
                      "plan/place_2/place/compute ik": 0}
    action = root.children[1]
    assert [s.name for s in decisive_stages(action)] == ["lower object", "compute ik"]
    assert all(stage_input(s, start) is moved for s in decisive_stages(action))
    again = Feedback.from_dict(json.loads(json.dumps(fb.to_dict())))
    assert again.moments == fb.moments and [f.moment for f in again.failures] == [f.moment for f in fb.failures]
    assert motion_feedback(root, STEPS).moments is None  # no start given: none stored
