"""A scene of this kitchen for an imported problem: its locations, foods, the knife, the boxes.

Fixed locations come from this kitchen's layout (catalogue.py: tray, cutting board, knife
holder, always present) and the plates and bowl the problem names stand where the benchmark's
NEAR layout puts them, at this kitchen's sizes; a location this kitchen does not have is an error.
Foods get their shape from the catalogue (a name such as `apple2` is an apple) and its size scaled
by the factor the importer measured from the authors' boxes (sizes.py), else the
catalogue's; the knife is the kitchen's.

Where a food stands on its location (the rule): the authors' boxes are normalised image
coordinates from a camera in front of the table, as ours is (image right = world +y, towards
b_bot; image down = world +x, towards the camera). The food's box centre, taken relative to its
location's box (from the problem's boxes, else `fixed_objects.json`), is mapped linearly into the
location's usable extent; the same map turns the box's extents into world extents, whose longer
side gives an elongated food's axis. Where the camera fitted to the photo (sizes.py) places
both the food and its location, that place relative to the location's centre is the target
instead (perspective makes the linear map misplace tall foods by a few centimetres), and the
fitted yaw the preferred one (between 0 and 90 degrees: a box does not tell a diagonal from its
mirror image, and the authors' diagonal foods mostly run from the image's top left to its
bottom right, which is this yaw). Without a usable box the food takes the free spot nearest
the location's centre, lying along the location's longer side. The spot is searched on a 1 cm
grid nearest the target, with the preferred axis, then turned by 90 degrees, in passes: inside the
location keeping 2 cm from foods already placed; overhanging the rim of a flat location (a plate,
the board: its centre on the location, its outline clear of every other location and fixture);
then touching the foods beside it; then turned by 45 degrees. Whether an overhanging food rests
there is for physics to judge, not the importer: no food is refused for lack of room. Only when
no spot keeps it out of the foods placed before it (the scene reader refuses interpenetrating
foods) is the problem refused. Every choice is a `Change`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from vilain_tamp.benchmark.catalogue import FIXED_LOCATIONS, FOODS, food_item, scene_dict
from vilain_tamp.benchmark.spec import NEAR
from vilain_tamp.curation.importer.pddl import Translation
from vilain_tamp.curation.importer.report import Change, ImportIssue
from vilain_tamp.curation.importer.shapes import Box
from vilain_tamp.world.scene.geometry import Prism, depth, fixture_prism, location_prism
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import Location, Scene, SceneError

HALF_PI = 1.570796
CLEARANCE = 0.02  # between foods on one location, for the fingers
GRID = 0.01
_FOOD_NAME = re.compile(r"^([a-z]+?)_?[0-9]+$")


class SceneRefused(Exception):
    """The problem asks for a kitchen this one is not; the issues say why."""

    def __init__(self, issues: list[ImportIssue]) -> None:
        super().__init__("; ".join(issue.render() for issue in issues))
        self.issues = issues


def read_boxes(data: Any, file: str) -> tuple[dict[str, Box], list[ImportIssue]]:
    """Boxes from the authors' JSON list `[[name, [xmin, ymin, xmax, ymax]], ...]`; bad entries are skipped."""
    if not isinstance(data, list):
        return {}, [ImportIssue(file, "bad_boxes", "expected a JSON list of [name, [x_min, y_min, x_max, y_max]]")]
    boxes: dict[str, Box] = {}
    issues: list[ImportIssue] = []
    for index, entry in enumerate(data[:1000]):
        coords = entry[1] if isinstance(entry, list) and len(entry) == 2 else None
        if not (isinstance(entry, list) and len(entry) == 2 and isinstance(entry[0], str) and isinstance(coords, list)
                and len(coords) == 4 and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in coords)):
            issues.append(ImportIssue(file, "bad_boxes", f"entry {index}: expected [name, [x_min, y_min, x_max, y_max]]; skipped"))
            continue
        x0, y0, x1, y1 = (float(v) for v in coords)
        if not (-0.01 <= x0 < x1 <= 1.01 and -0.01 <= y0 < y1 <= 1.01):
            issues.append(ImportIssue(file, "bad_boxes", f"entry {index} ({entry[0]}): expected 0 <= x_min < x_max <= 1 and "
                                      f"0 <= y_min < y_max <= 1 (coordinates normalised to the image); skipped"))
            continue
        name = entry[0].lower()
        if name in boxes:
            issues.append(ImportIssue(file, "bad_boxes", f"entry {index}: a second box for '{entry[0]}'; the first is used"))
            continue
        boxes[name] = Box(x0, y0, x1, y1)
    if len(data) > 1000:
        issues.append(ImportIssue(file, "bad_boxes", f"{len(data)} entries; only the first 1000 are read"))
    return boxes, issues


def catalogue_food(name: str) -> str | None:
    """The catalogue's food for an object name: `apple`, or `apple2` / `apple_2` as an apple."""
    if name in FOODS:
        return name
    match = _FOOD_NAME.match(name)
    return match.group(1) if match and match.group(1) in FOODS else None


def _corners(x: float, y: float, yaw: float, half: tuple[float, float]) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[x + c * a * half[0] - s * b * half[1], y + s * a * half[0] + c * b * half[1]]
                     for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])


@dataclass(frozen=True)
class _Room:
    """What a food placed on a location must keep clear of: the foods placed before it, the other
    locations and the fixtures (scene_geometry's prisms, which the scene reader checks)."""

    support: Location
    foods: list[Prism]
    others: list[Prism]

    def free(self, x: float, y: float, yaw: float, half: tuple[float, float], z: tuple[float, float], *,
             inside: bool, clearance: float) -> bool:
        """Whether the food fits at (x, y, yaw): its footprint inside the usable extent (`inside`), or
        only its centre on the location (overhanging the rim); `clearance` from every placed food."""
        if inside:
            if not self.support.fits(_corners(x, y, yaw, half), margin=0.003):
                return False
        elif not self.support.contains_xy(x, y, margin=0.005):
            return False
        grown = Prism((x, y), (half[0] + clearance, half[1] + clearance), yaw, *z)
        if any(depth(grown, food, heights=False) > 0.0 for food in self.foods):
            return False
        margin = Prism((x, y), (half[0] + 0.005, half[1] + 0.005), yaw, *z)
        return inside or all(depth(margin, other) <= 0.0 for other in self.others)


def _grid(location: Location, target: tuple[float, float]) -> list[tuple[float, float]]:
    """Grid points over the location's extent, nearest the target first (ties by x, y)."""
    cx, cy = location.centre
    nx, ny = int(location.size[0] / 2 / GRID), int(location.size[1] / 2 / GRID)
    points = [(round(cx + i * GRID, 3), round(cy + j * GRID, 3)) for i in range(-nx, nx + 1) for j in range(-ny, ny + 1)]
    return sorted(points, key=lambda p: (round(math.hypot(p[0] - target[0], p[1] - target[1]), 6), p))


#: the searches, in order: inside the location with room for the fingers, overhanging its rim (flat
#: locations: a plate, a board), then touching the foods beside it, then turned by 45 degrees
_PASSES = ((True, CLEARANCE, False), (False, CLEARANCE, False), (True, 0.003, False), (False, 0.003, False),
           (True, 0.003, True), (False, 0.003, True))


def _box_target(location: Location, food_box: Box, location_box: Box) -> tuple[float, float, float, float] | None:
    """The box rule: (x, y, x extent, y extent) in the world, or None when the box is not on the location's."""
    u = ((food_box.xmin + food_box.xmax) / 2 - location_box.xmin) / (location_box.xmax - location_box.xmin)
    v = ((food_box.ymin + food_box.ymax) / 2 - location_box.ymin) / (location_box.ymax - location_box.ymin)
    if not (0.0 <= u <= 1.0 and 0.0 <= v <= 1.0):
        return None
    ux, uy = location.usable_extent
    x = location.centre[0] + (v - 0.5) * ux
    y = location.centre[1] + (u - 0.5) * uy
    ex = (food_box.ymax - food_box.ymin) / (location_box.ymax - location_box.ymin) * ux
    ey = (food_box.xmax - food_box.xmin) / (location_box.xmax - location_box.xmin) * uy
    return round(x, 3), round(y, 3), ex, ey


def _place(file: str, name: str, size: tuple[float, float, float], room: _Room, boxes: dict[str, Box],
           seen: tuple[float, float, float] | None = None) -> tuple[float, float, float, Change | None, str]:
    """Where a food of `size` stands on its location: (x, y, yaw, the change that says so, or None if
    no layout keeps it apart from the others; why)."""
    location = room.support
    sx, sy, sz = size
    elongated = not math.isclose(sx, sy)
    ux, uy = location.usable_extent
    target = location.centre
    yaw = HALF_PI if elongated and uy > ux else 0.0
    before = "no box"
    why = "no usable box: the free spot nearest the location's centre"
    food_box, location_box = boxes.get(name), boxes.get(location.name)
    if food_box and location_box:
        mapped = _box_target(location, food_box, location_box)
        before = f"box {food_box} on {location.name}'s box {location_box}"
        if mapped is None:
            why = "its box's centre is not on the location's box: the free spot nearest the location's centre"
        else:
            x, y, ex, ey = mapped
            target = (x, y)
            yaw = (0.0 if ex >= ey else HALF_PI) if elongated else 0.0
            why = "box centre mapped into the location's extent"
            if seen is not None:
                target = (round(location.centre[0] + seen[0], 3), round(location.centre[1] + seen[1], 3))
                yaw = round(seen[2], 4) if elongated else 0.0
                why = "where and how the camera fitted to the photo shows it on its location"
    elif food_box:
        before = f"box {food_box}, but no box for {location.name}"
    flat = location.kind not in ("tray", "bowl")  # walls: nothing overhangs them
    z = (location.surface_z, location.surface_z + sz)
    candidates = [target] + _grid(location, target)
    for inside, clearance, diagonal in _PASSES:
        if not (inside or flat):
            continue
        turns = (yaw + math.pi / 4, yaw - math.pi / 4) if diagonal else (yaw, yaw + HALF_PI) if elongated else (yaw,)
        for turn in (round(t % math.pi, 4) if t != yaw else t for t in turns) if elongated or not diagonal else ():
            half = (sx / 2, sy / 2)
            for x, y in candidates:
                if room.free(x, y, turn, half, z, inside=inside, clearance=clearance):
                    room.foods.append(Prism((x, y), half, turn, *z))
                    said = [why] + (["the nearest spot that fits"] if (x, y) != tuple(target) else [])
                    turned = round(math.degrees((turn - yaw) % math.pi))
                    said += [f"turned by {min(turned, 180 - turned)} degrees to fit"] if turn != yaw else []
                    if not inside and not location.fits(_corners(x, y, turn, half), margin=0.0):
                        said.append(f"overhangs the {location.name}'s rim (physics decides whether it rests there)")
                    if clearance < CLEARANCE:
                        said.append(f"less than {CLEARANCE * 100:.0f} cm from the food beside it")
                    after = f"{name} at ({x:.3f}, {y:.3f}) on {location.name}, yaw {turn:.2f}"
                    return x, y, turn, Change(file, "placement", before, after, "; ".join(said)), ""
    return 0.0, 0.0, 0.0, None, (f"no layout keeps the {name} apart from the foods placed before it with its centre on "
                                 f"the {location.name} (a scene's foods may touch but not stand in one another)")


def food_locations(translation: Translation) -> dict[str, str]:
    """Each food's one location in the authors' initial state (foods with none or several are left out)."""
    out = {}
    for item, kind in translation.objects.items():
        facts = [atom for atom, _, _ in translation.at_nodes.get(item, []) if len(atom.args) == 2]
        if kind == "food" and len(facts) == 1 and catalogue_food(item):
            out[item] = facts[0].args[1]
    return out


def build_scene(translation: Translation, boxes: dict[str, Box], name: str, factors: dict[str, float] | None = None,
                seen: dict[str, tuple[float, float, float]] | None = None) -> tuple[Scene, list[Change]]:
    """The scene of this kitchen the problem describes; SceneRefused when it cannot be built.

    `factors` scales a food's catalogue size and `seen` says where it stands relative to its
    location's centre and its yaw (both measured in the photo, sizes.py); else the box
    rule decides."""
    file = translation.file
    issues: list[ImportIssue] = []
    fixed = [loc["name"] for loc in FIXED_LOCATIONS]
    known = fixed + [n for n in NEAR if n not in fixed]
    locations = [n for n, kind in translation.objects.items() if kind == "location"]
    for loc in locations:
        if loc not in known:
            issues.append(ImportIssue(file, "unknown_location", f"this kitchen has no location '{loc}' (it has {', '.join(known)})"))
    for tool in (n for n, kind in translation.objects.items() if kind == "tool"):
        if tool != "knife":
            issues.append(ImportIssue(file, "unknown_tool", f"this kitchen's only tool is the knife, not '{tool}'"))
    foods: list[tuple[str, str]] = []
    for item, kind in translation.objects.items():
        if kind not in ("food", "tool"):
            continue
        facts = [(atom, line, column) for atom, line, column in translation.at_nodes.get(item, []) if len(atom.args) == 2]
        if kind == "tool":
            if any(atom.args[1] != "knife_holder" for atom, _, _ in facts):
                atom, line, column = next(f for f in facts if f[0].args[1] != "knife_holder")
                issues.append(ImportIssue(file, "unsupported_state", f"{atom}: the knife starts in its holder in this kitchen", line, column))
            continue
        if catalogue_food(item) is None:
            issues.append(ImportIssue(file, "unknown_food", f"this kitchen does not know the food '{item}' (it knows "
                                      f"{', '.join(sorted(FOODS))}, also as apple2 or apple_2)"))
            continue
        if len(facts) != 1:
            issues.append(ImportIssue(file, "food_location", f"the {item} needs exactly one (At {item} LOCATION) fact, "
                                      f"found {len(facts)}", *(facts[1][1:] if len(facts) > 1 else (None, None))))
            continue
        where = facts[0][0].args[1]
        if where not in locations and where not in fixed:
            issues.append(ImportIssue(file, "food_location", f"{facts[0][0]}: '{where}' is not a location of the problem",
                                      facts[0][1], facts[0][2]))
        elif where == "knife_holder":
            issues.append(ImportIssue(file, "food_location", f"{facts[0][0]}: the knife holder holds only the knife",
                                      facts[0][1], facts[0][2]))
        else:
            foods.append((item, where))
    if issues:
        raise SceneRefused(issues)
    plates = {n: NEAR[n] for n in NEAR if n in locations and n not in fixed}
    try:
        empty = parse(scene_dict(name, "", plates, []), name)
    except SceneError as error:  # the kitchen's own layout: our bug if it fails
        raise RuntimeError(f"the kitchen layout does not parse: {error}") from None
    changes: list[Change] = []
    placed: list[Prism] = []
    items: list[tuple[str, str, tuple[float, float], float, tuple[float, float, float]]] = []
    for item, where in foods:
        factor = (factors or {}).get(item, 1.0)
        size = tuple(round(v * factor, 4) for v in FOODS[catalogue_food(item) or item][1])
        support = empty.location(where)
        others = [location_prism(loc) for loc in empty.locations if loc.name != where]
        room = _Room(support, placed, others + [fixture_prism(f) for f in empty.fixtures])
        x, y, yaw, change, problem = _place(file, item, size, room, boxes, (seen or {}).get(item))  # type: ignore[arg-type]
        if change is None:
            issues.append(ImportIssue(file, "no_layout", problem))
            continue
        changes.append(change)
        items.append((item, where, (x, y), yaw, size))  # type: ignore[arg-type]
    if issues:
        raise SceneRefused(issues)
    said = ", ".join(f"{item} on the {where}" for item, where, _, _, _ in items)
    try:
        scene = parse(_with_shapes(scene_dict(name, f"imported from {file}: {said}.", plates, []), items), name)
    except SceneError as error:
        raise SceneRefused([ImportIssue(file, "bad_scene", f"the scene built for it is refused: {error}")]) from None
    return scene, changes


def _with_shapes(scene: dict[str, Any],
                 items: list[tuple[str, str, tuple[float, float], float, tuple[float, float, float]]]) -> dict[str, Any]:
    """The scene dict with the foods added, each with its catalogue food's shape (`apple2` as an apple)
    at its size."""
    foods = []
    for item, where, xy, yaw, size in items:
        entry = food_item(catalogue_food(item) or item, where, xy, yaw, size)
        entry["name"] = item
        foods.append(entry)
    scene["items"] = foods + scene["items"]
    return scene
