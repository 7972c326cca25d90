"""The planning scene as the camera perceives it: item positions from detector boxes and depth.

By default TAMP plans on the scene file's true poses. With perceived poses (`--poses perceived`)
each movable item whose name matches a box gets its position from the depth pixels inside that
box: they are lifted to 3-D points (perception/camera_geometry.py), the points of the support (those
not above the surface under them by a margin) are dropped, the median of the rest is the
centre in x, y, and the item keeps its known size, shape and yaw (the object characteristics)
and is snapped onto the location whose region holds that centre. A wrong box so becomes a wrong
pose, and planning on it fails at the motion level, with feedback that says where the object was
thought to be (`with_perceived` in motion/feedback.py). The true scene stays for execution and judging.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np

from vilain_tamp.contract.perceived_pose import PerceivedPose
from vilain_tamp.perception.camera_geometry import CameraGeometry
from vilain_tamp.world.camera import render
from vilain_tamp.world.model.kitchen import KitchenModel, build_model
from vilain_tamp.world.scene.types import Item, Location, Pose, Scene
from vilain_tamp.world.state import initial_state

__all__ = ["PerceivedPose", "PerceivedScene", "perceived_scene", "placed_scene", "perceive", "noisy_boxes",
           "PERCEIVE_SIZE"]

PERCEIVE_SIZE = (640, 360)
ABOVE_SUPPORT_M = 0.008  # a point counts as the object's when this far above the surface under it
MAX_ABOVE_M = 0.35  # and no higher above it than this (an arm reaching over the box is not the object)
MIN_POINTS = 5
SLOT_SNAP_M = 0.05  # a tool perceived this close to its holder's slot is in the slot

Box = tuple[float, float, float, float]


@dataclass(frozen=True)
class PerceivedScene:
    """The scene to plan on, each perceived item's pose, and notes on what was done."""

    scene: Scene
    poses: dict[str, PerceivedPose]
    notes: list[str]

    def sentences(self) -> dict[str, str]:
        """name -> "the apple was perceived at (x, y) on tray"."""
        return {name: pose.sentence() for name, pose in self.poses.items()}


def _support_under(scene: Scene, x: float, y: float) -> Location | None:
    """The highest location whose region holds (x, y) (a board on the table wins over the table)."""
    holding = [loc for loc in scene.locations if loc.contains_xy(x, y)]
    return max(holding, key=lambda loc: (loc.surface_z, loc.name)) if holding else None


def _surface_heights(scene: Scene, xy: np.ndarray) -> np.ndarray:
    """Height of the surface under each point: the highest location top, or the table's top."""
    table = max((f.top_z for f in scene.fixtures if f.kind == "table"), default=0.77)
    heights = np.full(len(xy), table)
    for loc in scene.locations:
        dx, dy = xy[:, 0] - loc.centre[0], xy[:, 1] - loc.centre[1]
        inside = (np.hypot(dx, dy) <= loc.size[0] / 2) if loc.round else (
            (np.abs(dx) <= loc.size[0] / 2) & (np.abs(dy) <= loc.size[1] / 2))
        heights = np.where(inside, np.maximum(heights, loc.surface_z), heights)
    return heights


def _box_pixels(box: Box, geometry: CameraGeometry) -> tuple[np.ndarray, np.ndarray]:
    xmin, ymin, xmax, ymax = box
    u0, u1 = int(np.floor(xmin * geometry.width)), int(np.ceil(xmax * geometry.width))
    v0, v1 = int(np.floor(ymin * geometry.height)), int(np.ceil(ymax * geometry.height))
    u0, v0 = max(u0, 0), max(v0, 0)
    u1, v1 = min(max(u1, u0 + 1), geometry.width), min(max(v1, v0 + 1), geometry.height)
    vs, us = np.mgrid[v0:v1, u0:u1]
    return us.ravel(), vs.ravel()


def _place(scene: Scene, item: Item, x: float, y: float) -> tuple[Item | None, str]:
    """The item at (x, y), standing on the location under it, else on the fixture (the table) under
    it; None when nothing is under it (the box shows no place an object can be).

    On its own support it keeps its height (a knife rests in its holder's slot, below the top);
    on another it stands on that support's surface."""
    below = item.pose.xyz[2] - item.z_range()[0]  # centre above the item's lowest point
    if _in_slot(scene, item, x, y):
        return item, f"; in {item.on}'s slot (within {SLOT_SNAP_M} m of it): the slot fixes its pose"
    location = _support_under(scene, x, y)
    note = ""
    if location is not None:
        support = location.name
        surface = location.surface_z
    else:
        fixture = next((f for f in scene.fixtures if f.contains_xy(x, y)), None)
        if fixture is None:
            return None, f"; nothing to stand on at ({x:.3f}, {y:.3f}): left out of the planning scene"
        support, surface = fixture.name, fixture.top_z
        note = f"; no location holds ({x:.3f}, {y:.3f}): on the {fixture.name}"
    z = item.pose.xyz[2] if support == item.on else surface + below
    return replace(item, pose=Pose((x, y, z), item.pose.yaw), on=support), note


def _in_slot(scene: Scene, item: Item, x: float, y: float) -> bool:
    """A tool seen near where it rests in a holder: the slot, not the pixels, says where it is."""
    holder = next((loc for loc in scene.locations if loc.name == item.on and loc.kind == "holder"), None)
    return holder is not None and float(np.hypot(x - item.pose.xyz[0], y - item.pose.xyz[1])) <= SLOT_SNAP_M


def _centre(item: Item, seen_xy: np.ndarray, camera_xy: np.ndarray) -> tuple[float, float]:
    """The item's centre from the median of its visible points.

    The camera sees the near side of a solid, so the median lies short of the middle: it is
    pushed away from the camera by a quarter of the main shape's smaller extent (as
    perception/pose_reading.py starts its fit). Thin parts (a knife's blade) show few points, so the
    median is the main shape's (the grasped handle's) and no part offset is taken back."""
    away = seen_xy - camera_xy
    away = away / max(float(np.linalg.norm(away)), 1e-9)
    x, y = seen_xy + away * 0.25 * min(item.size[0], item.size[1])
    return float(x), float(y)


def perceived_scene(scene: Scene, boxes: Sequence[tuple[str, Sequence[float]]], depth: np.ndarray,
                    geometry: CameraGeometry) -> PerceivedScene:
    """The scene with every boxed item moved to where the depth inside its box puts it.

    Items without a box keep their pose (noted); boxes of anything but an item are the fixed
    scene and are not used. The first box of a name counts."""
    boxed: dict[str, Box] = {}
    for label, given in boxes:
        x0, y0, x1, y1 = (float(v) for v in given)
        boxed.setdefault(str(label), (x0, y0, x1, y1))
    seen: dict[str, tuple[float, float, int, str]] = {}
    for item in scene.items:
        found = boxed.get(item.name)
        if found is None:
            continue
        us, vs = _box_pixels(found, geometry)
        points = geometry.points(depth, us, vs)
        height = points[:, 2] - _surface_heights(scene, points[:, :2])
        above = points[(height > ABOVE_SUPPORT_M) & (height < MAX_ABOVE_M)]
        how = "points above the support"
        if len(above) < MIN_POINTS:  # nothing stands out of the surface there: the box's surface it is
            above, how = points, "nothing above the support in the box: the surface seen in it"
        x, y = _centre(item, np.median(above[:, :2], axis=0), geometry.position[:2])
        seen[item.name] = (x, y, len(above), f"{len(above)} {how}")
    return _moved(scene, seen, "no box for {name}")


def placed_scene(scene: Scene, positions: dict[str, tuple[float, float, str]], missing: str) -> PerceivedScene:
    """The scene with each item of `positions` (name -> x, y, how it was found) moved there, as
    `perceived_scene` moves them; `missing` says why another keeps its pose ("{name}" is filled in).
    For positions found another way than the rendered depth (a photo's camera, perception/photo_poses.py)."""
    return _moved(scene, {name: (x, y, 0, how) for name, (x, y, how) in positions.items()}, missing)


def _moved(scene: Scene, seen: dict[str, tuple[float, float, int, str]], missing: str) -> PerceivedScene:
    """The scene with the items of `seen` (name -> x, y, points, how) snapped onto the support there."""
    poses: dict[str, PerceivedPose] = {}
    notes: list[str] = []
    planned = scene
    for item in sorted(scene.items, key=lambda i: i.name):
        if item.name not in seen:
            notes.append(f"perceived poses: {missing.format(name=item.name)}; it keeps its pose from the scene")
            continue
        x, y, count, how = seen[item.name]
        placed, kept = _place(planned, item, x, y)
        error = float(np.hypot(x - item.pose.xyz[0], y - item.pose.xyz[1]))
        where = placed.on if placed is not None else "nothing"
        note = f"{item.name} at ({x:.3f}, {y:.3f}) on {where} from {how}{kept}"
        xyz = placed.pose.xyz if placed is not None else (x, y, item.pose.xyz[2])
        poses[item.name] = PerceivedPose(item.name, xyz, where, count, error, note)
        notes.append("perceived poses: " + note)
        planned = planned.with_item(placed) if placed is not None else replace(
            planned, items=tuple(i for i in planned.items if i.name != item.name))  # perceived nowhere
    order = {item.name: k for k, item in enumerate(scene.items)}  # the scene's item order, kept
    planned = replace(planned, items=tuple(sorted(planned.items, key=lambda i: order[i.name])))
    return PerceivedScene(planned, poses, notes)


def perceive(scene: Scene, boxes: Sequence[tuple[str, Sequence[float]]] | None = None, *,
             model: KitchenModel | None = None, size: tuple[int, int] = PERCEIVE_SIZE, box_noise: float = 0.0,
             seed: int = 0) -> PerceivedScene:
    """Render the true scene's depth and perceive it through `boxes` (default: the segmentation's
    boxes), the items' boxes first shifted by `box_noise` drawn from `seed` (`noisy_boxes`)."""
    model = model or build_model(scene)
    frame = render(model, initial_state(model, scene), size=size)
    chosen = noisy_boxes(frame.boxes if boxes is None else boxes, scene.item_names, box_noise, seed)
    return perceived_scene(scene, chosen, frame.depth, CameraGeometry.of(model, size))


def noisy_boxes(boxes: Sequence[tuple[str, Sequence[float]]], names: Sequence[str], sigma: float,
                seed: int) -> list[tuple[str, list[float]]]:
    """The boxes with each box of `names` shifted by Gaussian noise of `sigma` (normalised units),
    keeping its size and staying inside the image; drawn from `seed`, in the order of `boxes`
    (with `sigma` 0 nothing is drawn: the boxes as given)."""
    rng = np.random.default_rng(seed)
    wanted = set(names)
    out: list[tuple[str, list[float]]] = []
    for label, box in boxes:
        xmin, ymin, xmax, ymax = (float(v) for v in box)
        if label in wanted and sigma > 0:
            dx, dy = rng.normal(0.0, sigma, 2)
            dx = float(np.clip(dx, -xmin, 1.0 - xmax))
            dy = float(np.clip(dy, -ymin, 1.0 - ymax))
            xmin, xmax, ymin, ymax = xmin + dx, xmax + dx, ymin + dy, ymax + dy
        out.append((label, [xmin, ymin, xmax, ymax]))
    return out
