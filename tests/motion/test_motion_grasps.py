"""Top grasps hold what they grasp: the fingertips reach into the item's height.

Two grasps the motion level used to verify closed the fingers above the object: the knife's
handle (it hangs beside its holder, below the holder's top) and a food's 8 mm slices (the tips
kept 12 mm above the board).
"""

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.motion.grasps import (
    FINGERTIP_CLEARANCE,
    MIN_PAD_OVERLAP,
    SCOOP_CLEARANCE,
    TCP_TO_TIP,
    pads_reach,
    top_grasps,
)
from vilain_tamp.world.model.items import slices_size
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.types import Item, Pose


def test_the_knife_is_held_by_its_handle_not_above_it():
    scene = load_problem("slice_food", 1).scene()
    knife = scene.item("knife")
    holder = scene.location(knife.on)
    zmin, zmax = Item(knife.name, knife.kind, knife.shape, knife.size, knife.rgba, knife.pose, knife.on).z_range()
    assert zmax < holder.surface_z  # the handle lies below the holder's top
    cands = list(top_grasps(knife, knife.pose.xyz, holder.surface_z))
    assert cands
    for cand in cands:
        tips = cand.tcp[2, 3] - TCP_TO_TIP
        assert tips <= zmax - MIN_PAD_OVERLAP and cand.tcp[2, 3] >= zmin


def test_slices_are_scooped_from_just_above_the_board():
    scene = load_problem("slice_food", 1).scene()
    board = scene.location("cutting_board")
    size = slices_size(scene.item("cucumber"))
    slices = Item("cucumber_slices", "food", "cylinder", size, (1, 1, 1, 1),
                  Pose((board.centre[0], board.centre[1], board.surface_z + size[2] / 2 + 0.001), 0.0), board.name)
    assert list(top_grasps(slices, slices.pose.xyz, board.surface_z, clearance=FINGERTIP_CLEARANCE)) == []
    scooped = list(top_grasps(slices, slices.pose.xyz, board.surface_z, clearance=SCOOP_CLEARANCE))
    assert scooped and all(pads_reach(slices, c.tcp[2, 3]) for c in scooped)
    assert build_model(scene).objects["cucumber_slices"].size == size
