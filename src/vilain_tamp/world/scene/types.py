"""The records a scene is made of (robots, fixtures, locations, items) and the words they use.

These are plain immutable values with the geometry questions every layer asks of them (where
an item's corners are, whether a footprint fits a location, how high a surface is). Reading
them from JSON is `reader`, writing them `io`; see `scene` for the conventions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import numpy as np

from vilain_tamp.errors import InputError
from vilain_tamp.world.pose import from_xyz_yaw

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


class SceneError(InputError):
    """A scene file or dict that cannot be used: `where` is the source and JSON path of the field."""

    def __init__(self, message: str, *, path: str, source: str = "") -> None:
        self.path = path
        self.source = source
        where = f"{source}: {path}" if source else path
        super().__init__(message, where=where)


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
        (BOWL_FLOOR_FRACTION of the radius) to the rim, BOWL_WALL thick (as world/model/locations.py builds it)."""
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
