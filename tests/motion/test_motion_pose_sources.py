"""Pose sources and the fit check (motion/pose_sources.py) on the real kitchens.

Grasp poses come best first (for a fixture hold, those on the holding arm's side first); place
poses put the held object inside the location, standing on its surface; the fit check refuses a
location the object cannot fit, or that is already full, before any pose is tried.
"""

from __future__ import annotations

import numpy as np
import pytest

from vilain_tamp.motion.core import InterfaceState, SearchContext
from vilain_tamp.motion.pose_sources import fit_check, grasp_source, place_source
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.examples import resolve_scene
from vilain_tamp.world.state import initial_state


def ctx() -> SearchContext:
    return SearchContext.create(10.0, 1000, 0)


def base_distance(world, robot, tcp) -> float:
    return float(np.linalg.norm(tcp[:2, 3] - world.kinematics(robot).base[:2, 3]))


@pytest.mark.parametrize("near", ["a_bot", "b_bot"])
def test_a_fixture_hold_offers_the_holding_arms_side_first(world, start, near):
    source = grasp_source("apple", offsets=(0.3, -0.3), near=near, chords=(0.3,))
    cands = list(source(InterfaceState(start), world))
    assert cands
    distances = [round(base_distance(world, near, tcp), 2) for tcp, _, _ in cands]
    assert distances == sorted(distances)
    centre = world.item_now(start, "apple").pose.xyz
    first = cands[0][0]
    assert base_distance(world, near, first) < float(np.linalg.norm(np.asarray(centre[:2]) - world.kinematics(near).base[:2, 3]))
    assert [label for _, label, _ in cands] == [label for _, label, _ in source(InterfaceState(start), world)]


def test_grasps_of_an_object_not_in_the_scene_are_none(world, start):
    assert list(grasp_source("apple")(InterfaceState(start.remove_object("apple")), world)) == []


def test_place_poses_stand_the_held_object_inside_the_location(world, start):
    held = start.attach("apple", "a_bot")
    plate = world.scene.location("plate")
    grip = held.attachments["apple"].tcp_T_object
    cands = list(place_source("apple", "plate")(InterfaceState(held), world))
    assert len(cands) > 3
    ranks = [rank for _, _, rank in cands]
    assert ranks == sorted(ranks) and cands[0][1].startswith(f"at ({plate.centre[0]:+.2f}, {plate.centre[1]:+.2f})")
    radius = world.scene.item("apple").size[2] / 2
    for tcp, _, _ in cands:
        obj = tcp @ grip
        assert plate.contains_xy(obj[0, 3], obj[1, 3])
        assert obj[2, 3] - radius == pytest.approx(plate.surface_z + 0.002, abs=1e-6)  # resting on it, 2 mm above
        assert np.allclose(obj[:3, 2], (0.0, 0.0, 1.0), atol=1e-6)  # upright: only turned about z


def test_an_exact_place_pose_is_the_only_one(world, start):
    held = start.attach("apple", "a_bot")
    slot = start.object_pose("apple")
    (cand,) = list(place_source("apple", "plate", exact_pose=slot)(InterfaceState(held), world))
    tcp, label, rank = cand
    assert label == "back to its place" and rank == 0.0
    assert np.allclose(tcp @ held.attachments["apple"].tcp_T_object, slot, atol=1e-9)
    assert list(place_source("apple", "plate")(InterfaceState(start), world)) == []  # nothing held, nothing to place


def test_the_fit_check_passes_a_location_with_room(world, start):
    held = start.attach("apple", "a_bot")
    stage = fit_check(world, "apple", "plate")
    (outcome,) = list(stage.expand(InterfaceState(held), ctx()))
    assert outcome.state.world is held and not stage.failures and stage.type_name == "CheckFit"


def test_the_fit_check_refuses_a_knife_holder_by_physics_naming_the_cause_and_what_is_there(world, start):
    held = start.attach("apple", "a_bot")
    stage = fit_check(world, "apple", "knife_holder")
    assert list(stage.expand(InterfaceState(held), ctx())) == []
    (failure,) = stage.failures
    assert failure.kind == "rests_on_rim" and failure.robot == "a_bot" and failure.objects == ("apple", "knife_holder")
    assert failure.comment == "the apple rests on the rim of the knife_holder"
    assert failure.fit is not None and failure.fit.occupied_by == ("knife",)
    assert failure.details["causes"] == {"rests_on_rim": failure.details["checked"]}


def test_the_fit_check_passes_a_cucumber_longer_than_the_plate_and_refuses_it_on_the_small_bowls_rim():
    world = MotionWorld(build_model(resolve_scene("slice_serve_cucumber")))
    held = initial_state(world.model).attach("cucumber", "a_bot")
    across = fit_check(world, "cucumber", "plate")
    assert len(list(across.expand(InterfaceState(held), ctx()))) == 1 and not across.failures
    stage = fit_check(world, "cucumber", "bowl")
    assert list(stage.expand(InterfaceState(held), ctx())) == []
    (failure,) = stage.failures
    assert failure.kind == "rests_on_rim" and failure.objects == ("cucumber", "bowl")
    assert failure.fit is not None and failure.fit.object_extent == pytest.approx((0.21, 0.045), abs=1e-4)
    assert failure.location == "bowl" and failure.comment == "the cucumber rests on the rim of the bowl"
