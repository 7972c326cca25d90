"""Scene files: what stands where in the dual-arm kitchen, read strictly from JSON.

A scene names the robots (base poses), fixtures (the table, obstacles), locations (tray,
cutting board, knife holder, plates, bowls: places where things can stand) and items (foods and
tools, each standing on one location). Everything downstream (the MuJoCo model, the initial
world state, the rendered observation, the grounding of PDDL objects) is derived from it.

Scene files are untrusted input: unknown fields, wrong types, impossible sizes, duplicate
names, items that float or stand on nothing are rejected with a `SceneError` naming the JSON
path of the field, what was wrong and what was expected. Nothing is ever evaluated.

Conventions (metres, radians, world frame: z up, table top z = 0.77):
- `size` is always the full extent of the object's bounding box along its own x, y, z.
  Cylinders and capsules take their axis along the one extent that differs from the other two
  (which are the diameter); with three equal extents the axis is z. Spheres need three equal
  extents. Box and ellipsoid take any three.
- item `pose.xyz` is the centre of that bounding box, `pose.yaw` a rotation about world z.
- a location is axis aligned: `centre` [x, y], `size` [x extent, y extent, height]; plates and
  bowls are round (x extent = y extent = diameter). It stands on a fixture (`on`, default "table").
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from vilain_tamp.errors import InputError
from vilain_tamp.world.pose import from_xyz_yaw

__all__ = [
    "FORMAT_VERSION",
    "SceneError",
    "Pose",
    "Robot",
    "Fixture",
    "Location",
    "Part",
    "Item",
    "Scene",
    "ITEM_SHAPES",
    "ITEM_KINDS",
    "LOCATION_KINDS",
    "FIXTURE_KINDS",
    "TRAY_FLOOR",
    "BOWL_FLOOR",
    "BOWL_FLOOR_FRACTION",
    "BOWL_WALL",
    "TRAY_WALL",
    "parse",
    "load",
    "save",
    "to_dict",
    "dumps",
    "default_robots",
    "default_table",
    "example_scene_path",
    "list_example_scenes",
    "resolve_scene",
]

FORMAT_VERSION = 1
ITEM_SHAPES = ("box", "cylinder", "sphere", "capsule", "ellipsoid")
ITEM_KINDS = ("food", "tool")
LOCATION_KINDS = ("tray", "board", "plate", "bowl", "holder", "region")
FIXTURE_KINDS = ("table", "box")
ROBOT_MODELS = ("ur5e",)
TRAY_FLOOR = 0.01  # thickness of a tray's and a bowl's floor: items stand on it, inside the rim
BOWL_FLOOR = 0.01
TRAY_WALL = 0.012  # thickness of a tray's walls
BOWL_WALL = 0.008  # thickness of a bowl's slanted wall
#: floor radius / rim radius of a bowl: a wide serving bowl whose flat floor takes a food's slices
BOWL_FLOOR_FRACTION = 0.75
_REST_TOLERANCE = 0.015  # how far (m) a food's bottom may be from the surface it stands on
_OVERLAP_TOLERANCE = 0.002
_MAX_EXTENT = 5.0
_MAX_FILE_BYTES = 1 << 20
_NAME = re.compile(r"^[a-z][a-z0-9_]{0,47}$")
_RESERVED = {"world", "floor", "wall"}
_RESERVED_SUFFIXES = ("_wall", "_slices")  # bodies the model adds: a location's walls, a food's slices


class SceneError(InputError):
    """A scene file or dict that cannot be used: `where` is the source and JSON path of the field."""

    def __init__(self, message: str, *, path: str, source: str = "") -> None:
        self.path = path
        self.source = source
        where = f"{source}: {path}" if source else path
        super().__init__(message, where=where)


# --------------------------------------------------------------------------- records
@dataclass(frozen=True)
class Pose:
    """Position of a frame (bounding-box centre for items) and its yaw about world z."""

    xyz: tuple[float, float, float]
    yaw: float = 0.0

    def matrix(self) -> np.ndarray:
        """The pose as a 4x4 transform."""
        return from_xyz_yaw(self.xyz, self.yaw)


@dataclass(frozen=True)
class Robot:
    """One UR5e arm with its parallel gripper; `base` is DH frame 0 (z up) in the world."""

    name: str
    base: Pose
    model: str = "ur5e"
    home: tuple[float, ...] | None = None


@dataclass(frozen=True)
class Fixture:
    """A static obstacle: the table (top slab and legs) or a plain box."""

    name: str
    kind: str
    size: tuple[float, float, float]
    pose: Pose
    rgba: tuple[float, float, float, float]

    @property
    def top_z(self) -> float:
        """Height of the fixture's top surface."""
        return self.pose.xyz[2] + self.size[2] / 2.0

    def contains_xy(self, x: float, y: float) -> bool:
        """True if (x, y) lies over the fixture's footprint."""
        dx, dy = x - self.pose.xyz[0], y - self.pose.xyz[1]
        c, s = math.cos(-self.pose.yaw), math.sin(-self.pose.yaw)
        lx, ly = c * dx - s * dy, s * dx + c * dy
        return abs(lx) <= self.size[0] / 2 + 1e-9 and abs(ly) <= self.size[1] / 2 + 1e-9


@dataclass(frozen=True)
class Location:
    """A place where items stand (tray, board, plate, bowl, holder, region), axis aligned."""

    name: str
    kind: str
    centre: tuple[float, float]
    size: tuple[float, float, float]
    rgba: tuple[float, float, float, float]
    on: str = "table"
    base_z: float = 0.77  # top of the fixture it stands on (filled in by `parse`)

    @property
    def surface_z(self) -> float:
        """Height at which items placed here stand (inside the rim for trays and bowls)."""
        if self.kind == "tray":
            return self.base_z + TRAY_FLOOR
        if self.kind == "bowl":
            return self.base_z + BOWL_FLOOR
        return self.base_z + self.size[2]

    @property
    def top_z(self) -> float:
        """Highest point of the location (rim top for trays and bowls)."""
        return self.base_z + self.size[2]

    @property
    def round(self) -> bool:
        """Plates and bowls are discs; everything else is a box."""
        return self.kind in ("plate", "bowl")

    def contains_xy(self, x: float, y: float, margin: float = 0.0) -> bool:
        """True if (x, y) lies inside the footprint shrunk by `margin`."""
        dx, dy = x - self.centre[0], y - self.centre[1]
        if self.round:
            return math.hypot(dx, dy) <= self.size[0] / 2 - margin + 1e-9
        return abs(dx) <= self.size[0] / 2 - margin + 1e-9 and abs(dy) <= self.size[1] / 2 - margin + 1e-9

    @property
    def usable_extent(self) -> tuple[float, float]:
        """Full x and y extent of the region an item's footprint must stay inside.

        Inside the walls for trays, inside the rim's inner edge for bowls (the slanted wall is
        checked by collision), the whole top for plates, boards and regions. Round locations
        give their usable diameter twice.
        """
        sx, sy, _ = self.size
        if self.kind == "tray":
            return (sx - 2 * TRAY_WALL, sy - 2 * TRAY_WALL)
        if self.kind == "bowl":
            return (sx - 2 * BOWL_WALL, sx - 2 * BOWL_WALL)
        return (sx, sy)

    def inner_radius_at(self, z: float) -> float:
        """A bowl's inner radius at height `z` (world): its wall slants out from the floor's edge
        (BOWL_FLOOR_FRACTION of the radius) to the rim, BOWL_WALL thick (as world/model.py builds it)."""
        radius = self.size[0] / 2
        floor_r, height = radius * BOWL_FLOOR_FRACTION, self.size[2]
        slant = math.atan2(radius - floor_r, height)
        dz = min(max(z - self.base_z, 0.0), height)
        return floor_r + (radius - floor_r) * dz / height - BOWL_WALL / 2 / math.cos(slant)

    def fits(self, corners_xy: np.ndarray, margin: float = 0.0, z: float | None = None) -> bool:
        """True if every corner (rows of x, y) lies inside the usable region shrunk by `margin`;
        in a bowl, `z` (the height the outline lies at) narrows the region to the slanted wall."""
        ux, uy = self.usable_extent
        d = np.asarray(corners_xy, dtype=float)[:, :2] - np.asarray(self.centre)
        if self.round:
            room = ux / 2 if (self.kind != "bowl" or z is None) else min(ux / 2, self.inner_radius_at(z))
            return bool(np.all(np.hypot(d[:, 0], d[:, 1]) <= room - margin + 1e-9))
        return bool(np.all(np.abs(d[:, 0]) <= ux / 2 - margin + 1e-9) and np.all(np.abs(d[:, 1]) <= uy / 2 - margin + 1e-9))


@dataclass(frozen=True)
class Part:
    """Extra rigid geometry of an item, e.g. a knife's blade; `offset` is in the item frame."""

    shape: str
    size: tuple[float, float, float]
    offset: tuple[float, float, float]
    rgba: tuple[float, float, float, float]


@dataclass(frozen=True)
class Item:
    """A movable object: a food or a tool. The main shape is what a gripper grasps (a knife's handle)."""

    name: str
    kind: str
    shape: str
    size: tuple[float, float, float]
    rgba: tuple[float, float, float, float]
    pose: Pose
    on: str
    parts: tuple[Part, ...] = ()

    def footprint(self) -> tuple[float, float, float, float]:
        """World-aligned xy bounding rectangle (xmin, ymin, xmax, ymax) of all geometry."""
        corners = _item_corners(self)
        return (
            float(corners[:, 0].min()),
            float(corners[:, 1].min()),
            float(corners[:, 0].max()),
            float(corners[:, 1].max()),
        )

    def corners(self) -> np.ndarray:
        """World coordinates of the bounding-box corners of the main shape and every part (rows)."""
        return _item_corners(self)

    def z_range(self) -> tuple[float, float]:
        """Lowest and highest z of all geometry."""
        corners = _item_corners(self)
        return float(corners[:, 2].min()), float(corners[:, 2].max())


@dataclass(frozen=True)
class Scene:
    """A whole kitchen scene; immutable, edit with the `with_*` methods."""

    name: str
    robots: tuple[Robot, ...]
    fixtures: tuple[Fixture, ...]
    locations: tuple[Location, ...]
    items: tuple[Item, ...]
    description: str = ""
    _index: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        for group in (self.robots, self.fixtures, self.locations, self.items):
            for record in group:
                self._index.setdefault(record.name, record)

    def robot(self, name: str) -> Robot:
        """The robot called `name` (KeyError if absent)."""
        return self._get(name, Robot)

    def fixture(self, name: str) -> Fixture:
        """The fixture called `name`."""
        return self._get(name, Fixture)

    def location(self, name: str) -> Location:
        """The location called `name`."""
        return self._get(name, Location)

    def item(self, name: str) -> Item:
        """The item called `name`."""
        return self._get(name, Item)

    def has(self, name: str) -> bool:
        """True if any record of the scene is called `name`."""
        return name in self._index

    def _get(self, name: str, cls: type) -> Any:
        record = self._index.get(name)
        if not isinstance(record, cls):
            raise KeyError(f"scene {self.name!r} has no {cls.__name__.lower()} {name!r}")
        return record

    @property
    def robot_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.robots)

    @property
    def item_names(self) -> tuple[str, ...]:
        return tuple(i.name for i in self.items)

    @property
    def location_names(self) -> tuple[str, ...]:
        return tuple(loc.name for loc in self.locations)

    def surface_z(self, support: str) -> float:
        """Height at which things stand on a location or fixture."""
        record = self._index.get(support)
        if isinstance(record, Location):
            return record.surface_z
        if isinstance(record, Fixture):
            return record.top_z
        raise KeyError(f"scene {self.name!r} has no location or fixture {support!r}")

    def with_item(self, item: Item) -> "Scene":
        """Copy with `item` added, or replacing the item of the same name."""
        items = [i for i in self.items if i.name != item.name]
        items.append(item)
        return replace(self, items=tuple(items))

    def without_item(self, name: str) -> "Scene":
        """Copy without the item called `name`."""
        return replace(self, items=tuple(i for i in self.items if i.name != name))

    def with_location(self, location: Location) -> "Scene":
        """Copy with `location` added or replaced."""
        locations = [loc for loc in self.locations if loc.name != location.name]
        locations.append(location)
        return replace(self, locations=tuple(locations))


def _shape_corners(shape_size: Sequence[float], centre: np.ndarray, R: np.ndarray) -> np.ndarray:
    sx, sy, sz = (v / 2 for v in shape_size)
    local = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    return centre + local @ R.T


def _item_corners(item: Item) -> np.ndarray:
    T = item.pose.matrix()
    R, p = T[:3, :3], T[:3, 3]
    blocks = [_shape_corners(item.size, p, R)]
    for part in item.parts:
        blocks.append(_shape_corners(part.size, p + R @ np.asarray(part.offset), R))
    return np.vstack(blocks)


# --------------------------------------------------------------------------- defaults
_DEFAULT_RGBA: dict[str, tuple[float, float, float, float]] = {
    # foods
    "cucumber": (0.16, 0.52, 0.14, 1.0),
    "carrot": (0.98, 0.50, 0.05, 1.0),
    "apple": (0.66, 0.04, 0.09, 1.0),
    "tomato": (1.00, 0.30, 0.10, 1.0),
    "lemon": (0.98, 0.90, 0.15, 1.0),
    "eggplant": (0.35, 0.12, 0.40, 1.0),
    "potato": (0.72, 0.56, 0.33, 1.0),
    "banana": (0.98, 0.85, 0.25, 1.0),
    # location kinds
    "tray": (0.12, 0.30, 0.65, 1.0),
    "board": (0.80, 0.62, 0.38, 1.0),
    "plate": (0.96, 0.96, 0.94, 1.0),
    "bowl": (0.98, 0.98, 1.00, 1.0),
    "holder": (0.42, 0.27, 0.15, 1.0),
    "region": (0.70, 0.85, 0.70, 1.0),
    # fixtures and tools
    "table": (0.62, 0.62, 0.60, 1.0),
    "box": (0.55, 0.45, 0.65, 1.0),
    "tool": (0.10, 0.10, 0.10, 1.0),
    "food": (0.60, 0.70, 0.20, 1.0),
}


def default_robots() -> tuple[Robot, ...]:
    """The two arms of DESIGN.md section 5, facing each other across the table."""
    return (
        Robot("a_bot", Pose((0.0, -0.527, 0.75), math.pi / 2)),
        Robot("b_bot", Pose((0.0, 0.525, 0.75), -math.pi / 2)),
    )


def default_table() -> Fixture:
    """The kitchen table: 1.2 x 0.9 m, top at z = 0.77, centred on the workspace origin."""
    return Fixture("table", "table", (1.2, 0.9, 0.77), Pose((0.0, 0.0, 0.385), 0.0), _DEFAULT_RGBA["table"])


# --------------------------------------------------------------------------- parsing
class _Reader:
    """Typed accessors that raise SceneError with the JSON path of the offending field."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, path: str, message: str) -> SceneError:
        return SceneError(message, path=path, source=self.source)

    def obj(self, value: Any, path: str, required: Iterable[str], optional: Iterable[str]) -> dict:
        if not isinstance(value, Mapping):
            raise self.fail(path, f"expected an object, got {_show(value)}")
        required, optional = list(required), list(optional)
        allowed = required + optional
        for key in value:
            if key not in allowed:
                raise self.fail(_join(path, str(key)), f"unknown field (expected one of {', '.join(allowed)})")
        for key in required:
            if key not in value:
                raise self.fail(_join(path, key), "missing required field")
        return dict(value)

    def name(self, value: Any, path: str) -> str:
        if not isinstance(value, str) or not _NAME.match(value):
            raise self.fail(
                path, f"expected a name of lower-case letters, digits and '_' starting with a letter, got {_show(value)}"
            )
        return value

    def text(self, value: Any, path: str) -> str:
        if not isinstance(value, str):
            raise self.fail(path, f"expected a string, got {_show(value)}")
        return value

    def choice(self, value: Any, path: str, options: Sequence[str]) -> str:
        if not isinstance(value, str) or value not in options:
            raise self.fail(path, f"expected one of {', '.join(options)}, got {_show(value)}")
        return value

    def number(self, value: Any, path: str, *, low: float | None = None, high: float | None = None) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise self.fail(path, f"expected a finite number, got {_show(value)}")
        if (low is not None and value < low) or (high is not None and value > high):
            raise self.fail(path, f"expected a number in [{low}, {high}], got {_show(value)}")
        return float(value)

    def numbers(
        self,
        value: Any,
        path: str,
        count: int | tuple[int, ...],
        what: str = "numbers",
        *,
        positive: bool = False,
        low: float | None = None,
        high: float | None = None,
    ) -> tuple[float, ...]:
        counts = (count,) if isinstance(count, int) else count
        expected = " or ".join(str(c) for c in counts) + (" positive " if positive else " ") + what
        if low is not None or high is not None:
            expected += f" in [{low}, {high}]"
        ok = isinstance(value, list) and len(value) in counts
        if ok:
            for v in value:
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    ok = False
                elif positive and v <= 0:
                    ok = False
                elif (low is not None and v < low) or (high is not None and v > high):
                    ok = False
        if not ok:
            raise self.fail(path, f"expected {expected}, got {_show(value)}")
        return tuple(float(v) for v in value)

    def rgba(self, value: Any, path: str) -> tuple[float, float, float, float]:
        rgba = self.numbers(value, path, (3, 4), "colour components", low=0.0, high=1.0)
        return (rgba + (1.0,)) if len(rgba) == 3 else rgba  # type: ignore[return-value]

    def size(self, value: Any, path: str) -> tuple[float, float, float]:
        size = self.numbers(value, path, 3, "numbers (full extents x, y, z in metres)", positive=True)
        if max(size) > _MAX_EXTENT:
            raise self.fail(path, f"expected extents of at most {_MAX_EXTENT} m, got {_show(value)}")
        return size  # type: ignore[return-value]

    def pose(self, value: Any, path: str) -> Pose:
        data = self.obj(value, path, ["xyz"], ["yaw"])
        xyz = self.numbers(data["xyz"], _join(path, "xyz"), 3, low=-10.0, high=10.0)
        yaw = self.number(data.get("yaw", 0.0), _join(path, "yaw"), low=-4 * math.pi, high=4 * math.pi)
        return Pose(xyz, yaw)  # type: ignore[arg-type]

    def array(self, value: Any, path: str, *, max_len: int = 64) -> list:
        if not isinstance(value, list):
            raise self.fail(path, f"expected a list, got {_show(value)}")
        if len(value) > max_len:
            raise self.fail(path, f"expected at most {max_len} entries, got {len(value)}")
        return value


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def _show(value: Any) -> str:
    try:
        text = json.dumps(value)
    except (TypeError, ValueError):
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _check_shape(reader: _Reader, shape: str, size: tuple[float, float, float], path: str) -> None:
    if shape == "sphere" and not (math.isclose(size[0], size[1]) and math.isclose(size[1], size[2])):
        raise reader.fail(path, f"expected three equal extents (the diameter) for a sphere, got {list(size)}")
    if shape in ("cylinder", "capsule"):
        axis = _axis_of(size)
        if axis is None:
            raise reader.fail(
                path, f"expected two equal extents (the diameter) and one along the axis for a {shape}, got {list(size)}"
            )
        if shape == "capsule":
            diameter = size[(axis + 1) % 3]
            if size[axis] < diameter - 1e-9:
                raise reader.fail(
                    path, f"expected the capsule's length ({size[axis]}) to be at least its diameter ({diameter})"
                )


def _axis_of(size: Sequence[float]) -> int | None:
    """Axis index of a cylinder/capsule with these extents (None if no two extents are equal)."""
    x, y, z = size
    if math.isclose(x, y) and math.isclose(y, z):
        return 2
    if math.isclose(x, y):
        return 2
    if math.isclose(x, z):
        return 1
    if math.isclose(y, z):
        return 0
    return None


def parse(data: Any, source: str = "") -> Scene:
    """Validate a scene dict (as loaded from JSON) and build the `Scene`; raises SceneError."""
    r = _Reader(source)
    top = r.obj(data, "", ["name"], ["format", "description", "robots", "fixtures", "locations", "items"])
    if "format" in top and (isinstance(top["format"], bool) or top["format"] != FORMAT_VERSION):
        raise r.fail("format", f"expected {FORMAT_VERSION}, got {_show(top['format'])}")
    if not isinstance(top["name"], str) or not re.match(r"^[A-Za-z0-9_.-]{1,80}$", top["name"]):
        raise r.fail("name", f"expected 1-80 letters, digits, '_', '-' or '.', got {_show(top['name'])}")
    description = r.text(top.get("description", ""), "description")
    if len(description) > 2000:
        raise r.fail("description", f"expected at most 2000 characters, got {len(description)}")

    names: dict[str, str] = {}

    def claim(name: str, path: str) -> None:
        if name in _RESERVED or name.endswith(_RESERVED_SUFFIXES):
            raise r.fail(path, f"the name {name!r} is reserved (names may not end in {' or '.join(_RESERVED_SUFFIXES)})")
        if name in names:
            raise r.fail(path, f"duplicate name {name!r} (already used at {names[name]})")
        names[name] = path

    # robots
    robots: list[Robot] = []
    if "robots" in top:
        for i, raw in enumerate(r.array(top["robots"], "robots", max_len=4)):
            p = _join("robots", i)
            d = r.obj(raw, p, ["name", "base"], ["model", "home"])
            name = r.name(d["name"], _join(p, "name"))
            claim(name, _join(p, "name"))
            model = r.choice(d.get("model", "ur5e"), _join(p, "model"), ROBOT_MODELS)
            base = r.pose(d["base"], _join(p, "base"))
            home = None
            if "home" in d:
                home = r.numbers(d["home"], _join(p, "home"), 6, "joint angles (rad)", low=-2 * math.pi, high=2 * math.pi)
                if abs(home[2]) > math.pi:
                    raise r.fail(_join(p, "home") + "[2]", f"expected the elbow angle in [-pi, pi], got {home[2]}")
            robots.append(Robot(name, base, model, home))
        if not robots:
            raise r.fail("robots", "expected at least one robot")
    else:
        robots = list(default_robots())
        for robot in robots:
            claim(robot.name, "robots (default)")
    for robot in robots:
        for other in robots:
            if robot.name < other.name and (robot.name.startswith(other.name + "_") or other.name.startswith(robot.name + "_")):
                raise r.fail("robots", f"robot names {robot.name!r} and {other.name!r} clash as link prefixes")

    # fixtures
    fixtures: list[Fixture] = []
    if "fixtures" in top:
        for i, raw in enumerate(r.array(top["fixtures"], "fixtures")):
            p = _join("fixtures", i)
            d = r.obj(raw, p, ["name", "kind", "size", "pose"], ["rgba"])
            name = r.name(d["name"], _join(p, "name"))
            claim(name, _join(p, "name"))
            kind = r.choice(d["kind"], _join(p, "kind"), FIXTURE_KINDS)
            size = r.size(d["size"], _join(p, "size"))
            pose = r.pose(d["pose"], _join(p, "pose"))
            rgba = r.rgba(d["rgba"], _join(p, "rgba")) if "rgba" in d else _DEFAULT_RGBA[kind]
            fixtures.append(Fixture(name, kind, size, pose, rgba))
    else:
        fixtures = [default_table()]
        claim("table", "fixtures (default)")
    fixture_by_name = {f.name: f for f in fixtures}

    # locations
    locations: list[Location] = []
    for i, raw in enumerate(r.array(top.get("locations", []), "locations")):
        p = _join("locations", i)
        d = r.obj(raw, p, ["name", "kind", "centre", "size"], ["rgba", "on"])
        name = r.name(d["name"], _join(p, "name"))
        claim(name, _join(p, "name"))
        kind = r.choice(d["kind"], _join(p, "kind"), LOCATION_KINDS)
        centre = r.numbers(d["centre"], _join(p, "centre"), 2, "numbers (x, y)", low=-10.0, high=10.0)
        size = r.size(d["size"], _join(p, "size"))
        if kind in ("plate", "bowl") and not math.isclose(size[0], size[1]):
            raise r.fail(_join(p, "size"), f"expected equal x and y extents (the diameter) for a {kind}, got {list(size)}")
        if kind in ("tray", "bowl") and size[2] <= TRAY_FLOOR + 0.002:
            raise r.fail(_join(p, "size") + "[2]", f"expected a {kind} taller than its {TRAY_FLOOR} m floor, got {size[2]}")
        on = r.name(d.get("on", "table"), _join(p, "on"))
        if on not in fixture_by_name:
            raise r.fail(_join(p, "on"), f"expected the name of a fixture ({', '.join(fixture_by_name)}), got {on!r}")
        support = fixture_by_name[on]
        if not support.contains_xy(*centre):
            raise r.fail(_join(p, "centre"), f"expected a point over fixture {on!r}, got {list(centre)}")
        rgba = r.rgba(d["rgba"], _join(p, "rgba")) if "rgba" in d else _DEFAULT_RGBA[kind]
        locations.append(Location(name, kind, centre, size, rgba, on, support.top_z))  # type: ignore[arg-type]
    for i, a in enumerate(locations):
        for j in range(i):
            b = locations[j]
            if a.on == b.on and _footprints_overlap(_location_box(a), _location_box(b)):
                raise r.fail(_join("locations", i), f"location {a.name!r} overlaps location {b.name!r}")
    location_by_name = {loc.name: loc for loc in locations}

    # items
    items: list[Item] = []
    for i, raw in enumerate(r.array(top.get("items", []), "items")):
        p = _join("items", i)
        d = r.obj(raw, p, ["name", "kind", "shape", "size", "pose", "on"], ["rgba", "parts"])
        name = r.name(d["name"], _join(p, "name"))
        if name.endswith("_slices"):
            raise r.fail(_join(p, "name"), "names ending in '_slices' are reserved for the slices of a food")
        claim(name, _join(p, "name"))
        kind = r.choice(d["kind"], _join(p, "kind"), ITEM_KINDS)
        shape = r.choice(d["shape"], _join(p, "shape"), ITEM_SHAPES)
        size = r.size(d["size"], _join(p, "size"))
        _check_shape(r, shape, size, _join(p, "size"))
        pose = r.pose(d["pose"], _join(p, "pose"))
        on = r.name(d["on"], _join(p, "on"))
        if on not in location_by_name and on not in fixture_by_name:
            options = ", ".join(list(location_by_name) + list(fixture_by_name))
            raise r.fail(_join(p, "on"), f"expected the name of a location or fixture ({options}), got {on!r}")
        rgba = r.rgba(d["rgba"], _join(p, "rgba")) if "rgba" in d else _DEFAULT_RGBA.get(name, _DEFAULT_RGBA[kind])
        parts: list[Part] = []
        for k, raw_part in enumerate(r.array(d.get("parts", []), _join(p, "parts"), max_len=8)):
            pp = _join(_join(p, "parts"), k)
            dp = r.obj(raw_part, pp, ["shape", "size", "offset"], ["rgba"])
            pshape = r.choice(dp["shape"], _join(pp, "shape"), ITEM_SHAPES)
            psize = r.size(dp["size"], _join(pp, "size"))
            _check_shape(r, pshape, psize, _join(pp, "size"))
            offset = r.numbers(dp["offset"], _join(pp, "offset"), 3, low=-1.0, high=1.0)
            prgba = r.rgba(dp["rgba"], _join(pp, "rgba")) if "rgba" in dp else rgba
            parts.append(Part(pshape, psize, offset, prgba))  # type: ignore[arg-type]
        item = Item(name, kind, shape, size, rgba, pose, on, tuple(parts))  # type: ignore[arg-type]
        _check_support(r, item, p, location_by_name, fixture_by_name)
        items.append(item)
    for i, a in enumerate(items):
        for j in range(i):
            b = items[j]
            if _items_overlap(a, b):
                raise r.fail(_join("items", i), f"item {a.name!r} overlaps item {b.name!r}")

    return Scene(top["name"], tuple(robots), tuple(fixtures), tuple(locations), tuple(items), description)


def _location_box(loc: Location) -> tuple[float, float, float, float]:
    hx, hy = loc.size[0] / 2, loc.size[1] / 2
    return (loc.centre[0] - hx, loc.centre[1] - hy, loc.centre[0] + hx, loc.centre[1] + hy)


def _footprints_overlap(a: Sequence[float], b: Sequence[float], tol: float = _OVERLAP_TOLERANCE) -> bool:
    return a[0] < b[2] - tol and b[0] < a[2] - tol and a[1] < b[3] - tol and b[1] < a[3] - tol


def _items_overlap(a: Item, b: Item) -> bool:
    if not _footprints_overlap(a.footprint(), b.footprint()):
        return False
    (a0, a1), (b0, b1) = a.z_range(), b.z_range()
    return a0 < b1 - _OVERLAP_TOLERANCE and b0 < a1 - _OVERLAP_TOLERANCE


def _check_support(
    r: _Reader, item: Item, path: str, locations: Mapping[str, Location], fixtures: Mapping[str, Fixture]
) -> None:
    """Foods must stand on their support; every item must at least be over it."""
    x, y = item.pose.xyz[0], item.pose.xyz[1]
    bottom, _ = item.z_range()
    if item.on in locations:
        support = locations[item.on]
        surface = support.surface_z
        xmin, ymin, xmax, ymax = item.footprint()
        over = _footprints_overlap((xmin, ymin, xmax, ymax), _location_box(support), tol=0.0)
        inside = support.contains_xy(x, y)
    else:
        fixture = fixtures[item.on]
        surface = fixture.top_z
        over = inside = fixture.contains_xy(x, y)
    if item.kind == "food":
        if not inside:
            raise r.fail(_join(path, "pose.xyz"), f"expected the centre inside {item.on!r}, got ({x:.3f}, {y:.3f})")
        if abs(bottom - surface) > _REST_TOLERANCE:
            want = surface + (item.pose.xyz[2] - bottom)
            raise r.fail(
                _join(path, "pose.xyz") + "[2]",
                f"expected the item to stand on {item.on!r} (surface z = {surface:.3f}, so centre z = {want:.4f}), "
                f"got centre z = {item.pose.xyz[2]:.4f}",
            )
    elif not over:
        raise r.fail(_join(path, "pose.xyz"), f"expected the item over {item.on!r}, got ({x:.3f}, {y:.3f})")
    elif bottom < surface - 0.2 or bottom > surface + 0.2:
        raise r.fail(_join(path, "pose.xyz") + "[2]", f"expected the item within 0.2 m of {item.on!r}'s surface z = {surface:.3f}")


# --------------------------------------------------------------------------- writing
def _r(v: float) -> float:
    return round(float(v), 6)


def _pose_dict(pose: Pose) -> dict:
    out: dict[str, Any] = {"xyz": [_r(v) for v in pose.xyz]}
    if pose.yaw:
        out["yaw"] = _r(pose.yaw)
    return out


def to_dict(scene: Scene) -> dict:
    """The JSON-ready dict of a scene (what `save` writes and `parse` reads back)."""
    out: dict[str, Any] = {"format": FORMAT_VERSION, "name": scene.name}
    if scene.description:
        out["description"] = scene.description
    robots = []
    for robot in scene.robots:
        rd: dict[str, Any] = {"name": robot.name, "model": robot.model, "base": _pose_dict(robot.base)}
        if robot.home is not None:
            rd["home"] = [_r(v) for v in robot.home]
        robots.append(rd)
    out["robots"] = robots
    out["fixtures"] = [
        {"name": f.name, "kind": f.kind, "size": [_r(v) for v in f.size], "pose": _pose_dict(f.pose), "rgba": [_r(v) for v in f.rgba]}
        for f in scene.fixtures
    ]
    locations = []
    for loc in scene.locations:
        ld: dict[str, Any] = {
            "name": loc.name,
            "kind": loc.kind,
            "centre": [_r(v) for v in loc.centre],
            "size": [_r(v) for v in loc.size],
            "rgba": [_r(v) for v in loc.rgba],
        }
        if loc.on != "table":
            ld["on"] = loc.on
        locations.append(ld)
    out["locations"] = locations
    items = []
    for item in scene.items:
        idict: dict[str, Any] = {
            "name": item.name,
            "kind": item.kind,
            "shape": item.shape,
            "size": [_r(v) for v in item.size],
            "rgba": [_r(v) for v in item.rgba],
            "pose": _pose_dict(item.pose),
            "on": item.on,
        }
        if item.parts:
            idict["parts"] = [
                {"shape": pt.shape, "size": [_r(v) for v in pt.size], "offset": [_r(v) for v in pt.offset], "rgba": [_r(v) for v in pt.rgba]}
                for pt in item.parts
            ]
        items.append(idict)
    out["items"] = items
    return out


def dumps(scene: Scene) -> str:
    """Scene as pretty JSON text: one object per line inside each list, for readable diffs."""
    data = to_dict(scene)
    lines = ["{"]
    keys = list(data)
    for n, key in enumerate(keys):
        comma = "," if n < len(keys) - 1 else ""
        value = data[key]
        if isinstance(value, list):
            lines.append(f'  "{key}": [')
            for k, entry in enumerate(value):
                lines.append("    " + json.dumps(entry) + ("," if k < len(value) - 1 else ""))
            lines.append("  ]" + comma)
        else:
            lines.append(f'  "{key}": {json.dumps(value)}{comma}')
    lines.append("}")
    return "\n".join(lines) + "\n"


def save(scene: Scene, path: str | Path) -> None:
    """Write a scene file (validated again first, so we never write one we could not read)."""
    parse(to_dict(scene), str(path))
    Path(path).write_text(dumps(scene), encoding="utf-8")


def load(path: str | Path) -> Scene:
    """Read and validate a scene file; every problem is a SceneError naming file and field."""
    source = str(path)
    try:
        if Path(path).stat().st_size > _MAX_FILE_BYTES:
            raise SceneError(f"file larger than {_MAX_FILE_BYTES // 1024} KiB; a scene file is a few KiB", path="(file)", source=source)
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError("no such file", path="(file)", source=source) from None
    except (OSError, UnicodeDecodeError) as error:
        raise SceneError(f"cannot read the file: {error}", path="(file)", source=source) from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise SceneError(f"not valid JSON: {error.msg}", path=f"line {error.lineno} column {error.colno}", source=source) from None
    except RecursionError:
        raise SceneError("JSON nested too deeply", path="(file)", source=source) from None
    return parse(data, source)


# --------------------------------------------------------------------------- shipped examples
def _examples_folder():
    return resources.files("vilain_tamp").joinpath("data", "scenes")


def list_example_scenes() -> list[str]:
    """Names of the example scenes shipped in vilain_tamp/data/scenes (without .json)."""
    return sorted(p.name[:-5] for p in _examples_folder().iterdir() if p.name.endswith(".json"))


def example_scene_path(name: str) -> Path:
    """Path of a shipped example scene; InputError listing the known names if there is none."""
    stem = name[:-5] if name.endswith(".json") else name
    if re.match(r"^[A-Za-z0-9_-]+$", stem):
        candidate = _examples_folder().joinpath(f"{stem}.json")
        if candidate.is_file():
            return Path(str(candidate))
    raise InputError(f"no example scene {name!r} (known: {', '.join(list_example_scenes())})")


def resolve_scene(path_or_name: str | Path) -> Scene:
    """Load a scene given a file path or the name of a shipped example scene."""
    path = Path(path_or_name)
    if path.exists() or len(path.parts) > 1:
        return load(path)
    text = str(path_or_name)
    stem = text[:-5] if text.endswith(".json") else text
    if stem in list_example_scenes():
        return load(example_scene_path(stem))
    raise InputError(
        f"{text}: no such scene file or example scene (examples: {', '.join(list_example_scenes())})"
    )
