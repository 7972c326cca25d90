"""Where boxes a model draws on an imported problem's photo put the objects in this kitchen.

The import fitted this kitchen's pinhole camera model to the authors' photo and placed each food
by where that camera sees it relative to its location (curation/importer/sizes.py, scene.py); the
problem keeps that camera (perception/photo_camera.py). A box a model returns on the same photo
goes the same way: the ray through the box's centre meets the height of the food's centre above
each location the camera placed, which says where on that location, relative to its centre, the
food stands in the fitted camera's world; the location it stands on is the one it is nearest the
centre of, relative to the location's size (within a quarter beyond its edge: a food may overhang
a plate's rim), and that offset from this kitchen's centre of the location (scaled by the plate's
or bowl's size against its fitted diameter) is its position here. A food over no location the
camera placed keeps its pose from the scene (the import places none on the cutting board, whose
height in the authors' photos the fit cannot know), and the note says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Sequence

from vilain_tamp.perception.perceived_scene import PerceivedScene, noisy_boxes, placed_scene
from vilain_tamp.perception.photo_camera import PhotoCamera
from vilain_tamp.world.scene.types import Item, Location, Scene

#: how far out a food may stand on a location and still be on it (1: at its edge)
MAX_OUTSIDE = 1.25


@dataclass(frozen=True)
class PhotoPosition:
    """Where a box on the photo puts one item in this kitchen (x, y), on which location, and how."""

    name: str
    xy: tuple[float, float] | None  # None: the camera could not place it
    location: str
    note: str


def photo_positions(camera: PhotoCamera, scene: Scene,
                    boxes: Sequence[tuple[str, Sequence[float]]]) -> list[PhotoPosition]:
    """The positions in `scene` of its items boxed on the photo (the first box of a name counts)."""
    boxed: dict[str, tuple[float, float]] = {}
    for label, box in boxes:
        xmin, ymin, xmax, ymax = (float(v) for v in box)
        boxed.setdefault(str(label), ((xmin + xmax) / 2, (ymin + ymax) / 2))
    locations = {loc.name: loc for loc in scene.locations}
    out = []
    for item in scene.items:
        if item.name not in boxed:
            continue
        candidates = [found for name in sorted(camera.places) if name in locations
                      for found in [_on(camera, item, locations[name], boxed[item.name])] if found is not None]
        if not candidates:
            out.append(PhotoPosition(item.name, None, "", "no location the fitted camera placed holds its box"))
            continue
        reach, name, xy = min(candidates)
        out.append(PhotoPosition(item.name, xy, name, f"on {name} as the camera fitted to the photo sees its box "
                                 f"({reach:.2f} of the way from its centre to its edge)"))
    return out


def perceived_on_photo(camera: PhotoCamera, scene: Scene, boxes: Sequence[tuple[str, Sequence[float]]], *,
                       box_noise: float = 0.0, seed: int = 0) -> PerceivedScene:
    """The planning scene with the items where `camera` puts their boxes on its photo (shifted first
    by `box_noise` drawn from `seed`, as `perceive` shifts them); an item it cannot place keeps its pose."""
    found = photo_positions(camera, scene, noisy_boxes(boxes, scene.item_names, box_noise, seed))
    positions = {p.name: (p.xy[0], p.xy[1], p.note) for p in found if p.xy is not None}
    planning = placed_scene(scene, positions, "no box on the photo the fitted camera could place for {name}")
    unplaced = [f"perceived poses: {p.name}: {p.note}; it keeps its pose from the scene" for p in found if p.xy is None]
    return replace(planning, notes=planning.notes + unplaced)


def _on(camera: PhotoCamera, item: Item, location: Location,
        centre: tuple[float, float]) -> tuple[float, str, tuple[float, float]] | None:
    """(how far out, the location, the position here) of the item on `location`, or None if not on it."""
    lift = item.pose.xyz[2] - item.z_range()[0]  # its centre above its lowest point
    point = camera.ground_point(centre[0], centre[1], location.surface_z + lift)
    if point is None:
        return None
    cx, cy = camera.places[location.name]
    dx, dy = point[0] - cx, point[1] - cy
    fitted = camera.diameters.get(location.name)
    if fitted:
        reach, scale = math.hypot(dx, dy) / (fitted / 2), location.size[0] / fitted
    elif location.round:
        reach, scale = math.hypot(dx, dy) / (location.size[0] / 2), 1.0
    else:
        reach, scale = max(abs(dx) / (location.size[0] / 2), abs(dy) / (location.size[1] / 2)), 1.0
    if reach > MAX_OUTSIDE:
        return None
    return reach, location.name, (location.centre[0] + dx * scale, location.centre[1] + dy * scale)
