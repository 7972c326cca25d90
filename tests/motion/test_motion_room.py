"""Room on a location: outlines, their overlap, and the spots a place may use."""

import math

import numpy as np

from vilain_tamp.motion.room import (
    CLEARANCE,
    candidate_positions,
    convex_hull,
    footprint_at,
    free_spots,
    outlines_overlap,
)
from vilain_tamp.world.scene.types import Item, Location, Pose

BOWL = Location("bowl", "bowl", (0.44, 0.0), (0.26, 0.26, 0.07), (1, 1, 1, 1))
SMALL_BOWL = Location("bowl", "bowl", (0.44, 0.0), (0.16, 0.16, 0.06), (1, 1, 1, 1))
PLATE = Location("plate", "plate", (0.42, -0.22), (0.2, 0.2, 0.015), (1, 1, 1, 1))


def _slices(name, length, width, xy=(0.0, 0.0), yaw=0.0, on="bowl"):
    return Item(name, "food", "box", (length, width, 0.008), (1, 1, 1, 1), Pose((xy[0], xy[1], 0.784), yaw), on)


def test_the_hull_of_a_box_outline_is_its_four_corners_counter_clockwise():
    corners = footprint_at(_slices("s", 0.1, 0.04), (0.0, 0.0, 0.0), 0.0)
    hull = convex_hull(corners)
    assert len(hull) == 4
    area = 0.5 * sum(hull[k][0] * hull[(k + 1) % 4][1] - hull[(k + 1) % 4][0] * hull[k][1] for k in range(4))
    assert math.isclose(area, 0.1 * 0.04, rel_tol=1e-6)  # positive: counter-clockwise


def test_outlines_overlap_by_their_hulls_and_the_clearance_counts():
    a = footprint_at(_slices("a", 0.1, 0.04), (0.0, 0.0, 0.0), 0.0)
    touching = footprint_at(_slices("b", 0.1, 0.04), (0.0, 0.042, 0.0), 0.0)  # 2 mm apart
    far = footprint_at(_slices("c", 0.1, 0.04), (0.0, 0.06, 0.0), 0.0)
    turned = footprint_at(_slices("d", 0.1, 0.04), (0.06, 0.0, 0.0), math.pi / 2)  # across its end
    assert not outlines_overlap(a, touching)
    assert outlines_overlap(a, touching, clearance=CLEARANCE)
    assert not outlines_overlap(a, far, clearance=CLEARANCE)
    assert outlines_overlap(a, turned)


def test_servings_fill_a_bowl_from_its_wall_inwards_and_whole_items_go_to_the_middle():
    item = _slices("s", 0.07, 0.034)
    assert candidate_positions(BOWL, item) == [BOWL.centre]
    bowl = candidate_positions(BOWL, item, serving=True)
    assert bowl[-1] == BOWL.centre
    first = np.hypot(bowl[0][0] - BOWL.centre[0], bowl[0][1] - BOWL.centre[1])
    assert first > 0.1  # the outermost ring comes first
    assert candidate_positions(PLATE, item) == [PLATE.centre]  # an empty plate: its middle
    assert len(candidate_positions(PLATE, item, occupied=True)) > 1


def test_a_second_serving_finds_room_beside_the_first_in_a_serving_bowl_but_not_in_the_small_bowl():
    cucumber = _slices("cucumber_slices", 0.092, 0.045, on="x")
    turns = (0.0, math.pi / 6, -math.pi / 6, math.pi / 2)
    # the first serving as the wall-first order leaves it
    for bowl in (BOWL, SMALL_BOWL):
        first = next(free_spots(bowl, _slices("carrot_slices", 0.07, 0.034, on="x"), 0.784, turns, [], serving=True))
        carrot = _slices("carrot_slices", 0.07, 0.034, (first.x, first.y), first.dyaw)
        spots = list(free_spots(bowl, cucumber, 0.784, turns, [carrot], serving=True))
        there = footprint_at(carrot, carrot.pose.xyz, 0.0)
        for spot in spots:
            outline = footprint_at(cucumber, (spot.x, spot.y, 0.784), spot.dyaw)
            assert not outlines_overlap(outline, there, CLEARANCE)
            assert bowl.fits(outline, z=bowl.surface_z)
        assert bool(spots) == (bowl is BOWL)
