"""Items and the slices of each food in the MuJoCo model, as free-joint bodies.

A food's slices exist from the start, as one pre-allocated `<food>_slices` body parked out
of sight, so slicing moves bodies instead of recompiling the model.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vilain_tamp.world.model.geoms import add_geom, lighter, rgba_list, shape_axis, shape_geom
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import quat_from_matrix
from vilain_tamp.world.scene.types import Item

SLICE_COUNT = 4
SLICE_THICKNESS = 0.008
#: centre distance of neighbouring slices / their diameter: slices lie shingled, each overlapping
#: the previous by two thirds, so a food's slices make a compact serving that fits a bowl's floor
SLICE_PITCH = 0.35


def _add_item_body(spec: mujoco.MjSpec, name: str, pose: np.ndarray) -> mujoco.MjsBody:
    body = spec.worldbody.add_body(name=name, pos=list(pose[:3, 3]), quat=list(quat_from_matrix(pose[:3, :3])))
    body.add_freejoint(name=f"{name}_free")
    return body


def add_item(spec: mujoco.MjSpec, item: Item) -> None:
    """An item as a free-joint body at its scene pose: its main shape and every part."""
    body = _add_item_body(spec, item.name, item.pose.matrix())
    shape_geom(body, item.shape, item.size, item.rgba)
    for part in item.parts:
        shape_geom(body, part.shape, part.size, part.rgba, part.offset)


def slices_size(item: Item) -> tuple[float, float, float]:
    """Bounding box of a food's slices body: a row of SLICE_COUNT slices lying flat along local x
    (discs for round and elongated foods, rectangular slabs for a box-shaped food)."""
    along, across = _slice_extent(item)
    pitch = along * SLICE_PITCH
    return (pitch * (SLICE_COUNT - 1) + along, across, SLICE_THICKNESS)


def slices_shape(item: Item) -> str:
    """'box' for the slabs of a box-shaped food, 'cylinder' for the discs of any other."""
    return "box" if item.shape == "box" else "cylinder"


def _slice_extent(item: Item) -> tuple[float, float]:
    """(along the row, across it) of one slice lying flat: a disc the food's width (85% of it for
    a rounded food cut off its widest point); a box food's slab shows its two smaller sides."""
    sx, sy, sz = item.size
    if item.shape == "box":
        small, middle = sorted(item.size)[:2]
        return float(small), float(middle)
    if item.shape in ("capsule", "cylinder"):
        axis = shape_axis(item.size)
        diameter = float((sx, sy, sz)[(axis + 1) % 3])
        return diameter, diameter
    diameter = float(sorted(item.size)[1]) * 0.85
    return diameter, diameter


def add_slices(spec: mujoco.MjSpec, item: Item, parked: np.ndarray) -> None:
    """The slices body of a food, waiting at `parked` until the food is cut."""
    body = _add_item_body(spec, slices_name(item.name), parked)
    along, across = _slice_extent(item)
    pitch = along * SLICE_PITCH
    flesh = lighter(item.rgba, 0.45)
    skin = item.rgba
    first = -pitch * (SLICE_COUNT - 1) / 2
    slab = slices_shape(item) == "box"
    kind = mujoco.mjtGeom.mjGEOM_BOX if slab else mujoco.mjtGeom.mjGEOM_CYLINDER
    for k in range(SLICE_COUNT):
        x = first + k * pitch
        # overlapping slices, each a hair higher than the previous, like fanned-out slices
        z = (k - (SLICE_COUNT - 1) / 2) * 0.0001
        size = [along / 2, across / 2, SLICE_THICKNESS / 2] if slab else [along / 2, SLICE_THICKNESS / 2, 0]
        add_geom(body, type=kind, pos=[x, 0, z], size=size, rgba=rgba_list(skin))
        face = [along / 2 * 0.86, across / 2 * 0.86, 0.0003] if slab else [along / 2 * 0.86, 0.0003, 0]
        add_geom(body, visual=True, type=kind, pos=[x, 0, z + SLICE_THICKNESS / 2 + 0.0003], size=face, rgba=rgba_list(flesh))
