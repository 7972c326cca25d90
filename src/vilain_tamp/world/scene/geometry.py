"""The geometric sanity pass of a scene: robot bases apart and standing, nothing interpenetrating.

It runs in `reader.parse` once every record has its fields, so a scene that could only fail
late, as "planning failed", fails at the door with the JSON path of the record at fault. Each thing
is a set of vertical prisms: a fixture its bounding box; a location its box, or its disc for plates
and bowls, from its base to its rim; an item the box of its main shape and of each part; a robot's
base a disc of the UR5e's footprint from the floor (or its stand) to the top of its base link. No
two may interpenetrate by more than OVERLAP_TOLERANCE, except what stands on what: a location on
its fixture, an item on its support. Boxes, discs and intervals only (no MuJoCo): well under a
millisecond per scene. What prisms cannot see (a tray's walls, an arm at home) is `home`'s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from vilain_tamp.world.robots import ARM_LINK_SHAPES
from vilain_tamp.world.scene.checks import OVERLAP_TOLERANCE
from vilain_tamp.world.scene.fields import MIN_EXTENT, FieldReader, join_path
from vilain_tamp.world.scene.types import Fixture, Item, Location, Robot

#: m: a UR5e's base is a disc of 149 mm diameter (the "footprint" of Universal Robots' UR5e data
#: sheet); the model's base link (robots.py, 0.076 m) and pedestal (0.075 m half width) match it
ROBOT_BASE_RADIUS = 0.075
#: m: two bases whose centres are closer than two radii stand in each other
MIN_BASE_DISTANCE = 2 * ROBOT_BASE_RADIUS
#: m: the base link's height above DH frame 0, where the moving shoulder starts (robots.py)
BASE_LINK_HEIGHT = ARM_LINK_SHAPES[0].b[2]
#: m: how far a base may sit from a fixture's top and still stand on it, the fixture being its stand
STAND_TOLERANCE = 0.01
#: m: how far below the floor (z = 0) a fixture's bottom may reach (rounding in a file)
FLOOR_TOLERANCE = 0.001
#: m: how deep two static things (fixtures, locations of different fixtures) may overlap. They never
#: touch in the model (MuJoCo skips contacts between static bodies), so a slight overlap changes no
#: plan; the benchmark's pick_and_place 12 has an obstacle 5 mm into the tray's wall and both plates.
#: Deeper, whatever stands there would stand in the fixture.
STATIC_TOLERANCE = 0.01


@dataclass(frozen=True)
class Prism:
    """A vertical prism from z0 to z1 over a rectangle (centre, half extents, yaw) or, if `round`,
    over a disc of radius half[0]: nothing in a scene rolls or pitches, so this is all it needs."""

    centre: tuple[float, float]
    half: tuple[float, float]
    yaw: float
    z0: float
    z1: float
    round: bool = False


def depth(a: Prism, b: Prism, *, heights: bool = True) -> float:
    """How deep (m) two prisms interpenetrate: the lesser of the overlap of their outlines and of their
    heights (outlines only without `heights`); zero or less when they are apart or only touch."""
    flat = _flat_depth(a, b)
    return min(flat, min(a.z1, b.z1) - max(a.z0, b.z0)) if heights else flat


def _flat_depth(a: Prism, b: Prism) -> float:
    if a.round and b.round:
        return a.half[0] + b.half[0] - math.dist(a.centre, b.centre)
    if a.round or b.round:
        disc, rect = (a, b) if a.round else (b, a)
        (ux, uy), (vx, vy) = _axes(rect)
        dx, dy = disc.centre[0] - rect.centre[0], disc.centre[1] - rect.centre[1]
        lx, ly = abs(dx * ux + dy * uy), abs(dx * vx + dy * vy)
        hx, hy = rect.half
        if lx <= hx and ly <= hy:  # the disc's centre inside the rectangle
            return disc.half[0] + min(hx - lx, hy - ly)
        return disc.half[0] - math.hypot(max(lx - hx, 0.0), max(ly - hy, 0.0))
    # two rectangles: separating axes, the overlap along the axis where it is least
    dx, dy = b.centre[0] - a.centre[0], b.centre[1] - a.centre[1]
    return min(_reach(a, axis) + _reach(b, axis) - abs(dx * axis[0] + dy * axis[1]) for axis in _axes(a) + _axes(b))


def _axes(p: Prism) -> tuple[tuple[float, float], tuple[float, float]]:
    c, s = math.cos(p.yaw), math.sin(p.yaw)
    return ((c, s), (-s, c))


def _reach(p: Prism, axis: tuple[float, float]) -> float:
    """Half the width of a rectangle seen along `axis`."""
    (ux, uy), (vx, vy) = _axes(p)
    return p.half[0] * abs(ux * axis[0] + uy * axis[1]) + p.half[1] * abs(vx * axis[0] + vy * axis[1])


def fixture_prism(fixture: Fixture) -> Prism:
    """A fixture's bounding box (a table's top and legs alike)."""
    (x, y, z), (sx, sy, sz) = fixture.pose.xyz, fixture.size
    return Prism((x, y), (sx / 2, sy / 2), fixture.pose.yaw, z - sz / 2, z + sz / 2)


def location_prism(loc: Location) -> Prism:
    """A location from its base to its rim: a box, or a disc for plates and bowls."""
    return Prism(loc.centre, (loc.size[0] / 2, loc.size[1] / 2), 0.0, loc.base_z, loc.top_z, loc.round)


def item_prisms(item: Item) -> list[Prism]:
    """The bounding box of an item's main shape and of each part, turned by the item's yaw."""
    (x, y, z), yaw = item.pose.xyz, item.pose.yaw
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for (ox, oy, oz), (sx, sy, sz) in [((0.0, 0.0, 0.0), item.size)] + [(p.offset, p.size) for p in item.parts]:
        centre = (x + c * ox - s * oy, y + s * ox + c * oy)
        out.append(Prism(centre, (sx / 2, sy / 2), yaw, z + oz - sz / 2, z + oz + sz / 2))
    return out


def _worst(a: Sequence[Prism], b: Sequence[Prism]) -> float:
    return max(depth(p, q) for p in a for q in b)


def _clash(what: str, other: str, amount: float, expected: str) -> str:
    return f"{what} overlaps {other} by {amount:.3f} m; expected {expected}"


def check_geometry(
    r: FieldReader,
    robots: Sequence[Robot],
    robot_paths: Sequence[str],
    fixtures: Sequence[Fixture],
    locations: Sequence[Location],
    items: Sequence[Item],
) -> None:
    """Fail with the path of the first record that stands in another, or of a base standing nowhere."""
    tol = OVERLAP_TOLERANCE
    fixture_solids = [fixture_prism(f) for f in fixtures]
    location_solids = [location_prism(loc) for loc in locations]
    bases = _check_bases(r, robots, robot_paths, fixtures, fixture_solids, locations, location_solids)

    for i, fixture in enumerate(fixtures):
        path = join_path("fixtures", i)
        if fixture_solids[i].z0 < -FLOOR_TOLERANCE:
            raise r.fail(join_path(path, "pose.xyz") + "[2]", f"expected the fixture's bottom at or above the floor (z = 0), "
                                                              f"so a centre z of at least {fixture.size[2] / 2:g}, got {fixture.pose.xyz[2]:g}")
        for j in range(i):
            amount = depth(fixture_solids[i], fixture_solids[j])
            if amount > STATIC_TOLERANCE:
                raise r.fail(path, _clash(f"fixture {fixture.name!r}", f"fixture {fixtures[j].name!r}", amount,
                                          "fixtures apart (one may stand on another)"))

    for i, loc in enumerate(locations):
        path = join_path("locations", i)
        for j in range(i):
            # on one fixture the outlines must be apart (they are distinct places), else the solids
            same = loc.on == locations[j].on
            amount = depth(location_solids[i], location_solids[j], heights=not same)
            if amount > (tol if same else STATIC_TOLERANCE):
                raise r.fail(path, _clash(f"location {loc.name!r}", f"location {locations[j].name!r}", amount,
                                          "locations apart (they may touch)"))
        for j, fixture in enumerate(fixtures):
            amount = depth(location_solids[i], fixture_solids[j])
            if fixture.name != loc.on and amount > STATIC_TOLERANCE:
                raise r.fail(path, _clash(f"location {loc.name!r}", f"fixture {fixture.name!r}", amount,
                                          f"it clear of every fixture but the one it stands on ({loc.on!r})"))

    item_solids = [item_prisms(item) for item in items]
    for i, item in enumerate(items):
        path = join_path("items", i)
        for j in range(i):
            amount = _worst(item_solids[i], item_solids[j])
            if amount > tol:
                raise r.fail(path, _clash(f"item {item.name!r}", f"item {items[j].name!r}", amount, "items apart (they may touch)"))
        others = [(f"fixture {f.name!r}", f.name, s) for f, s in zip(fixtures, fixture_solids)]
        others += [(f"location {loc.name!r}", loc.name, s) for loc, s in zip(locations, location_solids)]
        for what, name, solid in others:
            amount = _worst(item_solids[i], [solid])
            if name != item.on and amount > tol:
                raise r.fail(path, _clash(f"item {item.name!r}", what, amount,
                                          f"it clear of everything but its support {item.on!r} (an item may touch only what it stands on)"))
        for robot, base in zip(robots, bases):
            amount = _worst(item_solids[i], [base])
            if amount > tol:
                raise r.fail(path, _clash(f"item {item.name!r}", f"the base of robot {robot.name!r}", amount, "it clear of every robot's base"))


def _check_bases(
    r: FieldReader,
    robots: Sequence[Robot],
    robot_paths: Sequence[str],
    fixtures: Sequence[Fixture],
    fixture_solids: Sequence[Prism],
    locations: Sequence[Location],
    location_solids: Sequence[Prism],
) -> list[Prism]:
    """Each base above the floor, apart from the others, and standing on the floor (its pedestal
    reaches down to z = 0) or on top of a fixture, its stand; returns the prism of each base."""
    bases = []
    for i, robot in enumerate(robots):
        path = join_path(robot_paths[i], "base.xyz")
        x, y, z = robot.base.xyz
        if z < MIN_EXTENT:
            raise r.fail(path + "[2]", f"expected the base at least {MIN_EXTENT} m above the floor (z = 0), where its "
                                       f"pedestal stands, got {z:g}")
        for j in range(i):
            apart = math.dist((x, y), robots[j].base.xyz[:2])
            if apart < MIN_BASE_DISTANCE:
                raise r.fail(path, f"expected the base of robot {robot.name!r} at least {MIN_BASE_DISTANCE:g} m from robot "
                                   f"{robots[j].name!r}'s (two UR5e base radii of {ROBOT_BASE_RADIUS} m), got {apart:.3f} m")
        stand = next((f for f in fixtures if f.contains_xy(x, y) and abs(z - f.top_z) <= STAND_TOLERANCE), None)
        base = Prism((x, y), (ROBOT_BASE_RADIUS, ROBOT_BASE_RADIUS), 0.0, stand.top_z if stand else 0.0, z + BASE_LINK_HEIGHT, True)
        for fixture, solid in zip(fixtures, fixture_solids):
            amount = depth(base, solid)
            if fixture is not stand and amount > OVERLAP_TOLERANCE:
                raise r.fail(path, f"expected the base of robot {robot.name!r} (radius {ROBOT_BASE_RADIUS} m, on a pedestal down "
                                   f"to the floor) clear of fixture {fixture.name!r}, or on its top (z = {fixture.top_z:.3f}, "
                                   f"within {STAND_TOLERANCE} m), but it stands {amount:.3f} m into it")
        for loc, solid in zip(locations, location_solids):
            amount = depth(base, solid)
            if amount > OVERLAP_TOLERANCE:
                raise r.fail(path, _clash(f"the base of robot {robot.name!r}", f"location {loc.name!r}", amount,
                                          "every base clear of every location"))
        bases.append(base)
    return bases
