"""Where released objects come to rest in the compact physics model of one location (world/settle.py)."""

import math

import numpy as np

from vilain_tamp.world.pose import from_xyz_yaw
from vilain_tamp.world.scene import Item, Location, Pose
from vilain_tamp.world.settle import Body, settle, tilt

WHITE = (1.0, 1.0, 1.0, 1.0)
PLATE = Location("plate", "plate", (0.4, -0.2), (0.2, 0.2, 0.015), WHITE)
BOWL = Location("bowl", "bowl", (0.4, 0.0), (0.16, 0.16, 0.06), WHITE)
CUCUMBER = Item("cucumber", "food", "capsule", (0.21, 0.045, 0.045), WHITE, Pose((0, 0, 0), 0.0), "plate")
CARROT = Item("carrot", "food", "capsule", (0.17, 0.034, 0.034), WHITE, Pose((0, 0, 0), 0.0), "bowl")


def test_a_cucumber_longer_than_the_plate_rests_across_it():
    release = from_xyz_yaw((0.4, -0.2, PLATE.surface_z + 0.0225 + 0.002), 0.4)
    rest = settle(PLATE, [Body("cucumber", CUCUMBER, release)])
    assert rest.at_rest and rest.touches[0] == {"support"}
    assert np.linalg.norm(rest.poses[0][:2, 3] - release[:2, 3]) < 0.005
    assert tilt(release, rest.poses[0]) < math.radians(3)


def test_a_cucumber_let_go_with_its_middle_past_the_edge_tips_onto_the_table():
    release = from_xyz_yaw((0.4 + 0.12, -0.2, PLATE.surface_z + 0.0225 + 0.002), 0.0)
    rest = settle(PLATE, [Body("cucumber", CUCUMBER, release)])
    assert "ground" in rest.touches[0]


def test_the_same_release_twice_is_one_simulation():
    release = from_xyz_yaw((0.41, -0.2, PLATE.surface_z + 0.0245), 0.1)
    first = settle(PLATE, [Body("cucumber", CUCUMBER, release)])
    assert settle(PLATE, [Body("cucumber", CUCUMBER, release.copy())]) is first


def test_slices_let_go_on_other_slices_lie_on_them_and_the_pile_stays_on_the_bowls_floor():
    floor = BOWL.surface_z
    below = Body("cucumber_slices", CUCUMBER, from_xyz_yaw((0.4, 0.02, floor + 0.006), 0.0), slices=True)
    above = Body("carrot_slices", CARROT, from_xyz_yaw((0.4, 0.0, floor + 0.016), 0.0), slices=True)
    rest = settle(BOWL, [above, below])
    assert rest.at_rest
    assert "cucumber_slices" in rest.touches[0] and "ground" not in rest.touches[0]
    assert "support" in rest.touches[1] and "ground" not in rest.touches[1]
    assert rest.names == ("carrot_slices", "cucumber_slices")


def test_a_carrot_longer_than_the_bowl_is_carried_by_its_rim():
    release = from_xyz_yaw((0.4, 0.0, BOWL.top_z + 0.02), 0.0)
    rest = settle(BOWL, [Body("carrot", CARROT, release)])
    assert rest.touches[0] == {"wall"}
    assert rest.rim_contact[0] is not None and rest.rim_contact[0] > BOWL.top_z - 0.006
