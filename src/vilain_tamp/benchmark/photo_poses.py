"""Where boxes a model draws on an imported problem's photo put the objects in this kitchen.

The importer fitted a camera to the authors' photo (import_sizes.py: this kitchen's pinhole
camera model, its height, pitch and focal length fitted to the fixed objects' boxes) and placed
each food by where that camera sees it relative to its location (import_scene.py). A box a model
returns on the same photo goes the same way: for each location the fitted camera knows (the
references and the problem's plates and bowls, `CameraFit.places`), the food's shape is fitted to
the box standing on that location's surface (`estimate_food`), which gives where it stands
relative to the location's centre (`CameraFit.offset`); that offset from this kitchen's location
centre is its position here. The location is the one the food stands on in the fitted camera's
world: the one whose centre it is nearest, relative to the location's size, within a quarter
beyond its edge (a food may overhang a plate's rim). A food the camera cannot place (no location holds it, or only the
cutting board, whose height in the authors' photos the fit cannot know) is left where the scene has
it, and the note says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from vilain_tamp.benchmark.catalogue import LOCATION_SIZES, location_kind
from vilain_tamp.benchmark.import_scene import catalogue_food
from vilain_tamp.benchmark.import_shapes import Box
from vilain_tamp.benchmark.import_sizes import UNKNOWN_HEIGHT, CameraFit, estimate_food
from vilain_tamp.world.scene import Location, Scene

#: how far out a food may stand on a location and still be on it (1: at its edge)
MAX_OUTSIDE = 1.25


def camera_record(fit: CameraFit) -> dict:
    """What an imported problem keeps of the fit (instruction.json's `observation_camera`), so boxes
    a model draws on the photo can be placed in this kitchen later."""
    return {"photo": list(fit.photo), "height_m": round(fit.height_m, 5), "pitch_deg": round(fit.pitch_deg, 4),
            "focal_px": round(fit.focal_px, 3), "references": list(fit.references),
            "places": {k: [round(v[0], 5), round(v[1], 5)] for k, v in fit.places.items()},
            "diameters_m": {k: round(v, 5) for k, v in fit.diameters.items()}}


def camera_from_record(data: object) -> CameraFit:
    """The fit an imported problem kept; ValueError saying what is malformed."""
    def number(value: object) -> float:
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
            raise ValueError(f"expected a number, got {value!r}")
        return float(value)

    if not isinstance(data, dict) or not {"photo", "height_m", "pitch_deg", "focal_px", "places"} <= set(data):
        raise ValueError("expected an object with photo, height_m, pitch_deg, focal_px and places")
    photo, places, diameters = data["photo"], data["places"], data.get("diameters_m", {})
    if not isinstance(photo, list) or len(photo) != 2 or not all(isinstance(v, int) and v > 0 for v in photo):
        raise ValueError(f"photo must be [width, height] in pixels, got {photo!r}")
    if not isinstance(places, dict) or not all(isinstance(v, list) and len(v) == 2 for v in places.values()):
        raise ValueError("places must map names to [x, y]")
    if not isinstance(diameters, dict):
        raise ValueError("diameters_m must map names to metres")
    height, focal = number(data["height_m"]), number(data["focal_px"])
    if height <= 0 or focal <= 0:
        raise ValueError("height_m and focal_px must be positive")
    return CameraFit((photo[0], photo[1]), height, number(data["pitch_deg"]), focal,
                     tuple(str(r) for r in data.get("references", [])), (), 0.0,
                     {str(k): number(v) for k, v in diameters.items()}, {},
                     {str(k): (number(v[0]), number(v[1])) for k, v in places.items()})


@dataclass(frozen=True)
class PhotoPosition:
    """Where a box on the photo puts one item in this kitchen (x, y), on which location, and how."""

    name: str
    xy: tuple[float, float] | None  # None: the camera could not place it
    location: str
    note: str


def photo_positions(fit: CameraFit, scene: Scene, boxes: Sequence[tuple[str, Sequence[float]]]) -> list[PhotoPosition]:
    """The positions in `scene` of the items boxed on the photo (the first box of a name counts)."""
    boxed: dict[str, Box] = {}
    for label, box in boxes:
        boxed.setdefault(str(label), Box(*(float(v) for v in box)))
    locations = {loc.name: loc for loc in scene.locations}
    out = []
    for item in scene.items:
        found = boxed.get(item.name)
        food = catalogue_food(item.name)
        if found is None or food is None:
            continue
        candidates = []
        for name in sorted(fit.places):
            location = locations.get(name)
            if location is None or name in UNKNOWN_HEIGHT:
                continue
            estimate = estimate_food(fit, item.name, food, name, found)
            diameter = LOCATION_SIZES[location_kind(name)][0] if name in fit.diameters else None
            offset = fit.offset(estimate, name, diameter)
            if offset is None:
                continue
            candidates.append((_outside(fit, name, location, estimate.xy), name,
                               (location.centre[0] + offset[0], location.centre[1] + offset[1])))
        held = [c for c in candidates if c[0] <= MAX_OUTSIDE]
        if not held:
            out.append(PhotoPosition(item.name, None, "", "no location the fitted camera knows holds its box"))
            continue
        reach, name, xy = min(held)
        out.append(PhotoPosition(item.name, xy, name, f"on {name} as the camera fitted to the photo sees its box "
                                 f"({reach:.2f} of the way from its centre to its edge)"))
    return out


def _outside(fit: CameraFit, name: str, location: Location, xy: tuple[float, float]) -> float:
    """How far out on `name` (in the fitted camera's world) the food stands: 0 at its centre, 1 at its
    edge (a plate's or bowl's fitted diameter, else this kitchen's size of it)."""
    cx, cy = fit.places[name]
    dx, dy = xy[0] - cx, xy[1] - cy
    if name in fit.diameters:
        return math.hypot(dx, dy) / (fit.diameters[name] / 2)
    if location.round:
        return math.hypot(dx, dy) / (location.size[0] / 2)
    return max(abs(dx) / (location.size[0] / 2), abs(dy) / (location.size[1] / 2))
