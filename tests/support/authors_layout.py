"""Boxes and photos in the authors' layout, made from this kitchen (never from their data).

`kitchen_boxes` projects this kitchen's fixed objects, plates and bowls and foods of known sizes
through our front camera (world/model/scenery.py, perception/camera_geometry.py) into boxes normalised
to a photo, as `bboxes/*.json` holds them; `write_photo` writes a plain PNG of the photo's size.
The fixture `tests/fixtures/vilain_dataset/` was made with them (its README says how).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Sequence

from vilain_tamp.benchmark.catalogue import FIXED_LOCATIONS, LOCATION_SIZES, location_kind, surface_of
from vilain_tamp.curation.importer.shapes import TABLE_Z, box_of, disc_points, food_points, solid_points
from vilain_tamp.curation.importer.sizes import our_camera

PHOTO = (1280, 720)
#: a food to project: name, catalogue food, scale factor, location, (x, y), yaw
Food = tuple[str, str, float, str, tuple[float, float], float]


def kitchen_boxes(plates: dict[str, tuple[float, float]], foods: Sequence[Food], photo: tuple[int, int] = PHOTO,
                  fixed: bool = True) -> list[list]:
    """`[[name, [x_min, y_min, x_max, y_max]], ...]` normalised to `photo`: the fixed locations (if
    `fixed`), the plates and bowls at their centres, and the foods."""
    camera = our_camera(photo)
    solids = []
    if fixed:
        solids += [(loc["name"], solid_points(tuple(loc["size"]), tuple(loc["centre"]), TABLE_Z)) for loc in FIXED_LOCATIONS]
    solids += [(name, disc_points(location_kind(name), LOCATION_SIZES[location_kind(name)][0], xy))
               for name, xy in plates.items()]
    solids += [(name, food_points(food, factor, xy, yaw, surface_of(on))) for name, food, factor, on, xy, yaw in foods]
    out = []
    for name, points in solids:
        x0, y0, x1, y1 = box_of(camera, points)
        out.append([name, [round(x0 / photo[0], 5), round(y0 / photo[1], 5), round(x1 / photo[0], 5), round(y1 / photo[1], 5)]])
    return out


def write_boxes(path: Path, boxes: list[list]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("[\n" + ",\n".join(f"    {json.dumps(entry)}" for entry in boxes) + "\n]\n", encoding="utf-8")


def write_photo(path: Path, photo: tuple[int, int] = PHOTO, fmt: str = "PNG") -> None:
    """A plain grey image of the photo's size (a few KiB): only its header matters to the importer."""
    from PIL import Image

    path.parent.mkdir(parents=True, exist_ok=True)
    Image.new("L", photo, 96).save(path, format=fmt)
