"""Room on a location: an item's outline, where it fits, and what is already there.

The outline rule proposes where a place (or a serving) is tried and in which order; physics
decides (motion/placement.py), so this never refuses. First come the spots where the item's
outline lies inside the location's usable region and keeps clear of the outlines already
standing there (so a bowl holds several servings side by side), then the spots on top of what is
there (a pile), then those that overhang the location's edge or rim (a long food across a plate).
Each spot carries the height the item is let go at: the floor, or just above what lies under it,
or the top of the walls it overhangs. Outlines are 2-D point sets (circles for round items, box
corners else); two outlines overlap when their convex hulls do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Iterable, Iterator

import numpy as np

from vilain_tamp.motion.grasps import place_positions
from vilain_tamp.world.robots import FINGER_THICKNESS
from vilain_tamp.world.scene.types import Item, Location, Pose

#: gap kept between a new item's outline and the outlines already on the location (m)
CLEARANCE = 0.004
#: centre distance of the rings of candidate positions in a round location (m)
RING_STEP = 0.015
#: candidate positions per full ring of a round location
RING_POINTS = 16
#: half the extra opening of the fingers when they let go (motion/actions.py RELEASE_GAP)
RELEASE_ROOM = 0.01


def outline_height(item: Item, surface_z: float) -> float:
    """The height an item's outline is judged at when it stands on `surface_z`: its widest level
    for a round item (a circle outline), its bottom for the box corners of anything else."""
    zmin, zmax = item.z_range()
    round_outline = item.shape == "sphere" or (item.shape in ("cylinder", "capsule", "ellipsoid")
                                              and math.isclose(item.size[0], item.size[1]) and not item.parts)
    return surface_z + ((zmax - zmin) / 2 if round_outline else 0.0)


def footprint_at(item: Item, xyz: tuple[float, float, float], dyaw: float) -> np.ndarray:
    """Outline points (x, y rows) of the item's geometry moved to `xyz` and turned by `dyaw` about z:
    a circle for an item round about z (a sphere, an upright cylinder), else its boxes' corners."""
    sx, sy, sz = item.size
    upright = item.shape in ("cylinder", "capsule", "ellipsoid") and math.isclose(sx, sy) and not item.parts
    if (item.shape == "sphere" or upright) and not item.parts:
        angles = np.linspace(0.0, 2 * math.pi, 24, endpoint=False)
        return np.column_stack([xyz[0] + sx / 2 * np.cos(angles), xyz[1] + sx / 2 * np.sin(angles)])
    x, y, z = (float(v) for v in xyz)
    return replace(item, pose=Pose((x, y, z), item.pose.yaw + dyaw)).corners()[:, :2]


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Vertices of the convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted({(round(float(x), 9), round(float(y), 9)) for x, y in np.asarray(points)[:, :2]})
    if len(pts) <= 2:
        return np.asarray(pts, dtype=float)

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    return np.asarray(lower[:-1] + upper[:-1], dtype=float)


def outlines_overlap(a: np.ndarray, b: np.ndarray, clearance: float = 0.0) -> bool:
    """True when the convex hulls of two outlines come closer than `clearance` (separating axes)."""
    ha, hb = convex_hull(a), convex_hull(b)
    for hull in (ha, hb):
        for k in range(len(hull)):
            edge = hull[(k + 1) % len(hull)] - hull[k]
            norm = math.hypot(edge[0], edge[1])
            if norm < 1e-12:
                continue
            axis = np.array([-edge[1], edge[0]]) / norm
            pa, pb = ha @ axis, hb @ axis
            if pa.max() + clearance <= pb.min() or pb.max() + clearance <= pa.min():
                return False
    return True


#: rank added to the spots on what is already there, and to those overhanging the location
ON_TOP, OVERHANG = 1000.0, 2000.0


@dataclass(frozen=True)
class Spot:
    """A position and turn to let the item go at, `lift` (m) above where it stands on the floor."""

    x: float
    y: float
    dyaw: float
    rank: float  # lower is tried first
    lift: float = 0.0


def candidate_positions(location: Location, item: Item, occupied: bool = False,
                        serving: bool = False) -> list[tuple[float, float]]:
    """(x, y) for the item's reference point, best first.

    A serving (a food's slices) goes into a bowl with room for two of it from its wall inwards
    (rings every RING_STEP, the outermost first, the middle last), so that a first serving leaves
    room for the next beside it; a bowl too small for two takes it in its middle first.
    Anything else in a plate or bowl goes to its middle, and, once the location holds something,
    to rings out to its usable radius. A box-shaped location offers the rings of
    `place_positions`. Positions that do not fit are filtered out by the caller.
    """
    cx, cy = location.centre
    if not location.round:
        return list(place_positions(location, item))
    wall_first = serving and location.kind == "bowl"
    if not wall_first and not occupied:
        return [(cx, cy)]
    rings = []
    for ring in range(1, int((location.usable_extent[0] / 2) / RING_STEP) + 1):
        radius = ring * RING_STEP
        rings.append([(cx + radius * math.cos(a), cy + radius * math.sin(a))
                      for a in ((k + 0.5 * (ring % 2)) * 2 * math.pi / RING_POINTS for k in range(RING_POINTS))])
    if wall_first:
        return [p for ring in reversed(rings) for p in ring] + [(cx, cy)]
    return [(cx, cy)] + [p for ring in rings for p in ring]


def _room_for_two(location: Location, item: Item, judge_z: float) -> bool:
    """Would two servings like `item` fit the location side by side, fingers between them?"""
    cx, cy = location.centre
    shift = item.size[1] / 2 + FINGER_THICKNESS + RELEASE_ROOM
    flat = replace(item, pose=Pose(item.pose.xyz, 0.0))
    return all(location.fits(footprint_at(flat, (cx, cy + side * shift, 0.0), 0.0), z=judge_z) for side in (1, -1))


def occupied_outlines(others: Iterable[Item]) -> list[tuple[str, np.ndarray]]:
    """(name, outline) of the objects already standing on a location."""
    return [(other.name, footprint_at(other, other.pose.xyz, 0.0)) for other in others]


def free_spots(location: Location, item: Item, z: float, turns: Iterable[float], others: Iterable[Item],
               serving: bool = False) -> Iterator[Spot]:
    """Where `item` (its reference point at height `z`) may be let go on `location`, best first
    (see the module docstring): inside the usable region (at the height its outline lies, for a
    bowl's slanted wall) and clear of the outlines of `others` by CLEARANCE; then on top of
    others; then overhanging. Positions first, then turns, as the place poses try them."""
    others = list(others)
    taken = occupied_outlines(others)
    judge_z = outline_height(item, location.surface_z)
    turns = tuple(turns)
    # a serving is held across its width: the fingers stand either side of it, and must clear the
    # servings already there as well (the item's own outline must clear the location's wall)
    held = replace(item, size=(item.size[0], item.size[1] + 2 * (FINGER_THICKNESS + RELEASE_ROOM), item.size[2])) \
        if serving else item
    if serving and location.kind == "bowl":  # wall first only where two such servings could lie side by side
        serving = _room_for_two(location, item, judge_z)
    positions = candidate_positions(location, item, occupied=bool(taken), serving=serving)
    on_top: list[Spot] = []
    overhang: list[Spot] = []
    for k, (x, y) in enumerate(positions):
        for j, dyaw in enumerate(turns):
            outline = footprint_at(item, (x, y, z), dyaw)
            rank = k + 0.2 * j
            # the fingers holding a serving reach as low as it: they too must clear walls and piles
            reach = footprint_at(held, (x, y, z), dyaw) if held is not item else outline
            if not location.fits(outline, z=judge_z):
                overhang.append(Spot(x, y, dyaw, OVERHANG + _overhang(location, outline) * 100 + rank,
                                     _lift(location, reach, others)))
                continue
            if any(outlines_overlap(reach, there, CLEARANCE) for _, there in taken):
                on_top.append(Spot(x, y, dyaw, ON_TOP + rank, _lift(location, reach, others)))
                continue
            yield Spot(x, y, dyaw, rank)
    yield from sorted(on_top, key=lambda spot: spot.rank)
    yield from sorted(overhang, key=lambda spot: spot.rank)


def _overhang(location: Location, outline: np.ndarray) -> float:
    """How far (m) the outline reaches past the location's usable region."""
    d = np.asarray(outline, dtype=float)[:, :2] - np.asarray(location.centre)
    ux, uy = location.usable_extent
    if location.round:
        return max(0.0, float(np.max(np.hypot(d[:, 0], d[:, 1]))) - ux / 2)
    return max(0.0, float(np.max(np.abs(d[:, 0]))) - ux / 2, float(np.max(np.abs(d[:, 1]))) - uy / 2)


def _lift(location: Location, outline: np.ndarray, others: list[Item]) -> float:
    """How far above the floor the item's bottom must be let go, so that its outline (with the
    fingers holding it, for a serving) clears the walls it overhangs (a bowl's slanted wall widens upwards: the height where the outline fits, at most
    the rim) and the objects its outline overlaps (it lands on top of them)."""
    floor = location.surface_z
    bottom = floor
    if location.kind in ("bowl", "tray") and not location.fits(outline):
        bottom = location.top_z
        if location.kind == "bowl":
            d = np.asarray(outline, dtype=float)[:, :2] - np.asarray(location.centre)
            needed = float(np.max(np.hypot(d[:, 0], d[:, 1])))
            lowest, highest = location.inner_radius_at(location.base_z), location.inner_radius_at(location.top_z)
            if needed <= highest:
                share = (needed - lowest) / max(highest - lowest, 1e-9)
                bottom = max(floor, location.base_z + share * location.size[2])
    for other in others:
        if outlines_overlap(outline, footprint_at(other, other.pose.xyz, 0.0)):
            bottom = max(bottom, other.z_range()[1])
    return bottom - floor
