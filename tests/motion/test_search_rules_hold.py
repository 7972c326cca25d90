"""The slice's culprit (motion/search_rules.py `hold_culprit`): a cut that meets the arm holding the
food down sends the search back to the fixture's next hold, past the tool grasps in between.

Plain callables stand in for the geometry, as in test_containers.py; the containers, the task and
its backjumps are the real ones.
"""

from vilain_tamp.contract.failures import Failure
from vilain_tamp.motion.containers import ActionContainer, StepRef, Task
from vilain_tamp.motion.core import FunctionStage, InterfaceState, Outcome
from vilain_tamp.motion.planning import plan_stages
from vilain_tamp.motion.search_rules import grasp_culprit

STEPS = [StepRef(1, "fixture", ("a_bot", "apple", "cutting_board")),
         StepRef(2, "equip_tool", ("b_bot", "knife", "knife_holder", "apple")),
         StepRef(3, "slice", ("b_bot", "knife", "apple", "cutting_board"))]


class HeldDown:
    """The part of a world state the rule reads: who holds the food down."""

    def __init__(self, holder: str | None) -> None:
        self.holder = holder

    def is_present(self, name: str) -> bool:
        return name == "apple"

    def fixtured_by(self, name: str) -> str | None:
        return self.holder if name == "apple" else None


def choices(name, values, holder=None):
    def fn(stage, state, ctx):
        for value in values:
            world = HeldDown(holder) if holder else state.world
            yield Outcome(state.with_world(world).with_properties(**{name: value}))
    return FunctionStage(f"choose {name}", fn, type_name="Generator")


def cut(good_hold: int, pair: tuple[str, str]):
    def fn(stage, state, ctx):
        if state.properties["hold"] == good_hold:
            yield Outcome(state)
        else:
            stage.fail("skill_pose_infeasible", "start pose: Collision", robot="b_bot", collisions=(pair,))
    return FunctionStage("slice poses", fn, type_name="SkillPoses")


def task(pair, holds=4, grasps=20, good_hold=3):
    actions = [ActionContainer(STEPS[0], [choices("hold", range(holds), holder="a_bot")], "Fixture"),
               ActionContainer(STEPS[1], [choices("grasp", range(grasps))], "Pick"),
               ActionContainer(STEPS[2], [cut(good_hold, pair)], "Slice")]
    for position, action in enumerate(actions):
        action.culprit = grasp_culprit(STEPS, position)
    return Task("plan", actions), actions


def test_a_cut_meeting_the_holding_arm_tries_the_next_hold():
    root, actions = task(("a_bot_forearm_link", "b_bot_gripper_base_link"))
    result = plan_stages(root, InterfaceState(world=HeldDown(None)))
    assert result.success and result.solution.state.properties["hold"] == 3
    assert actions[2].calls == 4  # one cut per hold, no tool grasp tried twice
    assert len(actions[1].solutions) == 4


def test_a_cut_meeting_something_else_backtracks_over_the_tool_grasps_first():
    """The block beside the board is not the hold's doing: every tool grasp of the first hold is tried,
    and the slice's 40 fresh attempts are spent before the good hold comes."""
    root, actions = task(("block", "knife"))
    result = plan_stages(root, InterfaceState(world=HeldDown(None)))
    assert not result.success
    assert actions[2].calls > 40 and len(actions[1].solutions) > 40


def test_the_rule_asks_only_about_a_slice_after_a_fixture_of_its_food():
    pair = (("a_bot_wrist_3_link", "b_bot_forearm_link"),)
    failure = Failure(("plan", "slice_3", "slice poses"), "skill_pose_infeasible", "start pose", collisions=pair)
    state = InterfaceState(world=HeldDown("a_bot"))
    assert grasp_culprit(STEPS, 2)(state, [failure]) == 0
    assert grasp_culprit(STEPS, 2)(InterfaceState(world=HeldDown("b_bot")), [failure]) is None  # someone else holds it
    no_pair = Failure(("plan", "slice_3", "slice poses"), "skill_pose_infeasible", "end pose out of reach")
    assert grasp_culprit(STEPS, 2)(state, [failure, no_pair]) is None  # not every failure names the holder
    adjacent = [STEPS[0], StepRef(2, "slice", ("b_bot", "knife", "apple", "cutting_board"))]
    assert grasp_culprit(adjacent, 1)(state, [failure]) is None  # the fixture is the previous action anyway
