"""Placement judged by physics (motion/placement.py): a long food across a plate, one that slides
off a support too small for it, two foods' slices piled in one bowl; and how the place poses,
the fit check and the feedback use the judgement."""

from dataclasses import replace

import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.contract.failures import PLACEMENT_KINDS, FailureKind
from vilain_tamp.motion.placement import judge_release, judge_resting
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model import build_model
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import from_xyz_yaw
from vilain_tamp.world.state import initial_state


@pytest.fixture(scope="module")
def world():
    """slice_and_serve/07's kitchen (a 21 cm cucumber, a 17 cm carrot, a 20.6 cm plate, a 16 cm bowl),
    with plate2 shrunk to a 6 cm saucer."""
    scene = load_problem("slice_and_serve", 7).scene()
    saucer = replace(scene.location("plate2"), size=(0.06, 0.06, 0.015))
    return MotionWorld(build_model(scene.with_location(saucer)))


def _on(world, location, food, xy, yaw, lift=0.002):
    loc = world.scene.location(location)
    half = world.scene.item(food).size[1] / 2
    return from_xyz_yaw((xy[0], xy[1], loc.surface_z + half + lift), yaw)


def test_a_cucumber_longer_than_the_plate_rests_across_it(world):
    plate = world.scene.location("plate")
    assert world.scene.item("cucumber").size[0] > plate.size[0]
    verdict = judge_release(world, initial_state(world.model), "cucumber", "plate", _on(world, "plate", "cucumber", plate.centre, 0.5))
    assert verdict.stable, verdict.comment
    assert abs(verdict.pose[2, 3] - _on(world, "plate", "cucumber", plate.centre, 0.5)[2, 3]) < 0.004


def test_a_cucumber_balances_on_a_saucer_under_its_middle_and_slides_off_one_beside_it(world):
    saucer = world.scene.location("plate2")
    state = initial_state(world.model)
    assert judge_release(world, state, "cucumber", "plate2", _on(world, "plate2", "cucumber", saucer.centre, 0.0)).stable
    verdict = judge_release(world, state, "cucumber", "plate2",
                            _on(world, "plate2", "cucumber", (saucer.centre[0] + 0.045, saucer.centre[1]), 0.0))
    assert verdict.cause is FailureKind.SLIDES_OFF and verdict.cause in PLACEMENT_KINDS
    assert verdict.comment == "the cucumber slides off the plate2"


def test_two_foods_slices_pile_up_in_the_small_bowl(world):
    bowl = world.scene.location("bowl")
    state = initial_state(world.model)
    first, second = slices_name("cucumber"), slices_name("carrot")
    state = state.add_object(first, from_xyz_yaw((bowl.centre[0], bowl.centre[1] + 0.015, bowl.surface_z + 0.006), 0.0), on="bowl")
    verdict = judge_release(world, state, second, "bowl",
                            from_xyz_yaw((bowl.centre[0], bowl.centre[1], bowl.surface_z + 0.016), 0.3))
    assert verdict.stable, verdict.comment
    assert verdict.pose[2, 3] > bowl.surface_z + 0.008  # on the cucumber's slices, not beside them
    both = state.add_object(second, verdict.pose, on="bowl")
    assert judge_resting(world, both, "bowl").stable


def test_a_carrot_across_the_small_bowl_rests_on_its_rim(world):
    bowl = world.scene.location("bowl")
    release = from_xyz_yaw((bowl.centre[0], bowl.centre[1], bowl.top_z + 0.02), 0.0)
    verdict = judge_release(world, initial_state(world.model), "carrot", "bowl", release)
    assert verdict.cause is FailureKind.RESTS_ON_RIM and "rim of the bowl" in verdict.comment


def test_slices_let_go_beside_those_on_a_saucer_fall_onto_the_table_for_want_of_room(world):
    saucer = world.scene.location("plate2")
    state = initial_state(world.model)
    state = state.add_object(slices_name("carrot"), from_xyz_yaw((*saucer.centre, saucer.surface_z + 0.006), 0.0), on="plate2")
    cx, cy = saucer.centre
    verdict = judge_release(world, state, slices_name("cucumber"), "plate2",
                            from_xyz_yaw((cx, cy + 0.045, saucer.surface_z + 0.006), 0.0))
    assert verdict.cause is FailureKind.NO_ROOM
    assert verdict.comment.startswith("no room on the plate2 beside the carrot slices")


def test_an_apple_let_go_exactly_over_a_tomatos_top_only_balances_there_and_is_refused():
    """In simulation a sphere let go over the very top of an ellipsoid stays there; let go 3 mm
    aside it rolls off. A pose that only balances is no place (the real release is never exact)."""
    scene = load_problem("pick_and_place", 10).scene()
    world = MotionWorld(build_model(scene))
    plate = scene.location("plate")
    tomato, apple = scene.item("tomato").size[2], scene.item("apple").size[2]
    state = initial_state(world.model).with_object_pose(
        "tomato", from_xyz_yaw((*plate.centre, plate.surface_z + tomato / 2), 0.0), on="plate")
    over_the_top = from_xyz_yaw((*plate.centre, plate.surface_z + tomato + apple / 2 + 0.002), 0.0)
    verdict = judge_release(world, state, "apple", "plate", over_the_top)
    assert verdict.cause is FailureKind.NOT_AT_REST
    assert verdict.comment.startswith("the apple does not come to rest on the tomato: it only balances there")
    beside = from_xyz_yaw((plate.centre[0], plate.centre[1] + 0.075, plate.surface_z + apple / 2 + 0.002), 0.0)
    assert judge_release(world, state, "apple", "plate", beside).stable  # beside it, on the plate, it rests
