"""Grasp and place candidates (motion/grasps.py) on the scenes' own items: their geometry and order.

test_motion_grasps.py checks that the fingertips reach into what they grasp (knife handle,
slices); this file checks what the candidates are: across an elongated food, round a round one,
on a chord off its middle, best first in a fixed order, and where places are offered.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vilain_tamp.motion.grasps import (
    FINGERTIP_CLEARANCE,
    TCP_TO_TIP,
    TILTS,
    approach_offset,
    grasp_height,
    is_elongated,
    place_positions,
    top_grasps,
)
from vilain_tamp.world.robots import FINGER_DEPTH, GRIPPER_OPEN
from vilain_tamp.world.scene.examples import resolve_scene
from vilain_tamp.world.scene.types import Item, Pose


@pytest.fixture(scope="module")
def kitchen():
    return resolve_scene("slice_serve_cucumber")


@pytest.fixture(scope="module")
def apple_kitchen():
    return resolve_scene("pick_place_apple")


def grasps(item, surface, **kw):
    return list(top_grasps(item, np.asarray(item.pose.xyz), surface, **kw))


def tilt_of(tcp) -> float:
    """Angle between the approach axis and straight down."""
    return math.acos(float(np.clip(-tcp[2, 2], -1.0, 1.0)))


def test_an_elongated_food_is_grasped_across_its_length(kitchen):
    cucumber, tray = kitchen.item("cucumber"), kitchen.location("tray")
    assert is_elongated(cucumber)
    cands = grasps(cucumber, tray.surface_z, offsets=(0.0, 0.25, -0.25))
    assert len(cands) == 3 * 2 * len(TILTS)  # offsets x flips x tilts
    long_axis = np.array([math.cos(cucumber.pose.yaw), math.sin(cucumber.pose.yaw), 0.0])  # size[0] lies along yaw
    centre = np.asarray(cucumber.pose.xyz)
    length = max(cucumber.size[:2])
    for cand in cands:
        assert abs(float(np.dot(cand.tcp[:3, 1], long_axis))) < 1e-9  # the fingers close across the cucumber
        assert cand.width == pytest.approx(min(cucumber.size[:2]))
        along = float(np.dot(cand.tcp[:3, 3] - centre, long_axis))
        assert min(abs(along - off * length) for off in (0.0, 0.25, -0.25)) < 1e-9
        assert tilt_of(cand.tcp) <= max(TILTS) + 1e-9
        assert np.allclose(cand.tcp[:3, :3].T @ cand.tcp[:3, :3], np.eye(3), atol=1e-9)  # a proper rotation
    first = cands[0]
    assert np.allclose(first.tcp[:2, 3], centre[:2]) and tilt_of(first.tcp) < 1e-9  # the middle, straight down
    assert first.tcp[2, 3] == pytest.approx(grasp_height(cucumber, tray.surface_z))


def test_candidates_come_best_first_in_a_fixed_order(kitchen, apple_kitchen):
    for item, surface in ((kitchen.item("cucumber"), 0.78), (apple_kitchen.item("apple"), 0.78)):
        one, two = grasps(item, surface), grasps(item, surface)
        costs = [c.cost for c in one]
        assert costs == sorted(costs)
        assert [c.label for c in one] == [c.label for c in two]
        assert all(np.array_equal(a.tcp, b.tcp) for a, b in zip(one, two))
        tilted = [i for i, c in enumerate(one) if tilt_of(c.tcp) > 1e-9]
        assert tilted and tilted[0] > 0 and tilt_of(one[0].tcp) < 1e-9  # straight down comes first


def test_a_round_food_is_grasped_across_its_middle_from_several_directions(apple_kitchen):
    apple = apple_kitchen.item("apple")
    assert not is_elongated(apple)
    cands = grasps(apple, 0.78, yaw_steps=4)
    assert len(cands) == 4 * 2 * len(TILTS)
    centre = np.asarray(apple.pose.xyz)
    assert all(np.allclose(c.tcp[:2, 3], centre[:2], atol=1e-9) for c in cands)
    closing = {round(math.degrees(math.atan2(c.tcp[1, 1], c.tcp[0, 1])) % 180) for c in cands if tilt_of(c.tcp) < 1e-9}
    assert closing == {0, 45, 90, 135}
    assert all(c.width == pytest.approx(apple.size[0]) for c in cands)


def test_a_chord_hold_grips_off_the_middle_with_a_narrower_grip(apple_kitchen):
    apple = apple_kitchen.item("apple")
    cands = [c for c in grasps(apple, 0.78, chords=(0.3,)) if tilt_of(c.tcp) < 1e-9]
    radius = apple.size[0] / 2
    inner = 0.3 * apple.size[0] - FINGER_DEPTH / 2
    assert cands and all(c.width == pytest.approx(2 * math.sqrt(radius ** 2 - inner ** 2)) for c in cands)
    for cand in cands:
        offset = cand.tcp[:2, 3] - np.asarray(apple.pose.xyz[:2])
        assert np.linalg.norm(offset) == pytest.approx(0.3 * apple.size[0])
        assert abs(float(np.dot(offset, cand.tcp[:2, 1]))) < 1e-9  # the fingers close along the chord
    assert len({tuple(np.round(c.tcp[:2, 3], 6)) for c in cands}) == 8  # from 2 x yaw_steps sides


def test_an_item_wider_than_the_open_gripper_has_no_grasp():
    wide = Item("melon", "food", "sphere", (GRIPPER_OPEN + 0.01,) * 3, (1, 1, 1, 1), Pose((0.1, 0.0, 0.83), 0.0), "tray")
    long_and_wide = Item("loaf", "food", "box", (0.3, GRIPPER_OPEN, 0.08), (1, 1, 1, 1), Pose((0.1, 0.0, 0.82), 0.0), "tray")
    assert grasps(wide, 0.78) == [] and grasps(long_and_wide, 0.78) == []


def test_grasp_height_keeps_the_fingertips_off_the_support(kitchen):
    flat = Item("biscuit", "food", "box", (0.05, 0.05, 0.02), (1, 1, 1, 1), Pose((0.1, 0.0, 0.79), 0.0), "tray")
    assert grasp_height(flat, 0.78) == pytest.approx(0.78 + TCP_TO_TIP + FINGERTIP_CLEARANCE)
    tall = Item("bottle", "food", "cylinder", (0.05, 0.05, 0.2), (1, 1, 1, 1), Pose((0.1, 0.0, 0.88), 0.0), "tray")
    assert grasp_height(tall, 0.78) == pytest.approx(0.88)  # its middle


def test_place_positions_start_at_the_centre_and_stay_inside(apple_kitchen):
    plate, apple = apple_kitchen.location("plate"), apple_kitchen.item("apple")
    spots = list(place_positions(plate, apple))
    assert spots[0] == plate.centre and len(spots) == len(set(spots)) > 1
    assert all(plate.contains_xy(x, y) for x, y in spots)
    assert spots == list(place_positions(plate, apple))
    rings = sorted({round(math.dist(spot, plate.centre), 6) for spot in spots[1:]})
    assert rings and all(r == pytest.approx(0.05) or r == pytest.approx(0.10) for r in rings)


def test_the_approach_pose_is_back_along_the_approach_axis(apple_kitchen):
    cand = grasps(apple_kitchen.item("apple"), 0.78)[len(TILTS) - 1]  # a tilted one
    pre = approach_offset(cand.tcp, 0.08)
    assert np.allclose(pre[:3, :3], cand.tcp[:3, :3])
    assert np.allclose(pre[:3, 3], cand.tcp[:3, 3] - 0.08 * cand.tcp[:3, 2])
