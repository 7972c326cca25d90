"""Reading a scene: a dict as loaded from JSON in, a checked `Scene` out, or a `SceneError`.

The reader goes through the file section by section (robots, fixtures, locations, items),
checks each field's type with `fields`, fills in what a file may leave out from
`defaults`, and checks the physics of what it built with `checks`. Nothing in
the input is ever evaluated. Last come the geometric sanity pass (`geometry`: bases apart and
standing, nothing interpenetrating) and, in the compiled model, the start itself (`home`:
the arms at home and the items collision free), so no scene the planner cannot start from gets in.
"""

from __future__ import annotations

import math
import re
from typing import Any

from vilain_tamp.world.scene.checks import check_kind_size, check_shape, check_support
from vilain_tamp.world.scene.defaults import DEFAULT_RGBA, default_robots, default_table
from vilain_tamp.world.scene.fields import (
    MAX_COORDINATE,
    MAX_OFFSET,
    FieldReader,
    join_path,
    pair,
    show_value,
    triple,
)
from vilain_tamp.world.scene.geometry import check_geometry
from vilain_tamp.world.scene.home import check_initial_state
from vilain_tamp.world.scene.types import (
    FIXTURE_KINDS,
    FORMAT_VERSION,
    ITEM_KINDS,
    ITEM_SHAPES,
    LOCATION_KINDS,
    ROBOT_MODELS,
    Fixture,
    Item,
    Location,
    Part,
    Robot,
    Scene,
)

#: words of PDDL that cannot name an object of a problem (names become PDDL objects)
PDDL_WORDS = {"and", "not", "or", "imply", "forall", "exists", "when", "either", "define", "domain", "problem",
              "object", "increase", "decrease"}
RESERVED_NAMES = {"world", "floor", "wall"} | PDDL_WORDS
RESERVED_SUFFIXES = ("_wall", "_slices")  # bodies the model adds: a location's walls, a food's slices
JOINT_LIMIT = 2 * math.pi  # rad: a UR5e joint turns two turns at most (robots.ARM_JOINT_LIMITS)


def parse(data: Any, source: str = "") -> Scene:
    """Validate a scene dict (as loaded from JSON) and build the `Scene`; raises SceneError."""
    r = FieldReader(source)
    top = r.obj(data, "", ["name"], ["format", "description", "robots", "fixtures", "locations", "items"])
    if "format" in top and (isinstance(top["format"], bool) or top["format"] != FORMAT_VERSION):
        raise r.fail("format", f"expected {FORMAT_VERSION}, got {show_value(top['format'])}")
    if not isinstance(top["name"], str) or not re.fullmatch(r"[A-Za-z0-9_.-]{1,80}", top["name"]):
        raise r.fail("name", f"expected 1-80 letters, digits, '_', '-' or '.', got {show_value(top['name'])}")
    description = r.text(top.get("description", ""), "description")
    if len(description) > 2000:
        raise r.fail("description", f"expected at most 2000 characters, got {len(description)}")

    names: dict[str, str] = {}

    def claim(name: str, path: str) -> None:
        if name in RESERVED_NAMES or name.endswith(RESERVED_SUFFIXES):
            what = "a word of PDDL" if name in PDDL_WORDS else f"names may not end in {' or '.join(RESERVED_SUFFIXES)}"
            raise r.fail(path, f"the name {name!r} is reserved ({what})")
        if name in names:
            raise r.fail(path, f"duplicate name {name!r} (already used at {names[name]})")
        names[name] = path

    # robots
    robots: list[Robot] = []
    robot_paths: list[str] = []  # where each robot is said, for the checks that come after all sections
    if "robots" in top:
        for i, raw in enumerate(r.array(top["robots"], "robots", max_len=4)):
            p = join_path("robots", i)
            d = r.obj(raw, p, ["name", "base"], ["model", "home"])
            name = r.name(d["name"], join_path(p, "name"))
            claim(name, join_path(p, "name"))
            model = r.choice(d.get("model", "ur5e"), join_path(p, "model"), ROBOT_MODELS)
            base = r.pose(d["base"], join_path(p, "base"))
            home = None
            if "home" in d:
                home = r.numbers(d["home"], join_path(p, "home"), 6, "joint angles (rad)", low=-JOINT_LIMIT, high=JOINT_LIMIT)
                if abs(home[2]) > math.pi:
                    raise r.fail(join_path(p, "home") + "[2]", f"expected the elbow angle in [-pi, pi], got {home[2]}")
            robots.append(Robot(name, base, model, home))
            robot_paths.append(p)
        if not robots:
            raise r.fail("robots", "expected at least one robot")
    else:
        robots = list(default_robots())
        for robot in robots:
            claim(robot.name, "robots (default)")
            robot_paths.append(f"robots (default {robot.name})")
    for robot in robots:
        for other in robots:
            if robot.name < other.name and (robot.name.startswith(other.name + "_") or other.name.startswith(robot.name + "_")):
                raise r.fail("robots", f"robot names {robot.name!r} and {other.name!r} clash as link prefixes")

    # fixtures
    fixtures: list[Fixture] = []
    if "fixtures" in top:
        for i, raw in enumerate(r.array(top["fixtures"], "fixtures")):
            p = join_path("fixtures", i)
            d = r.obj(raw, p, ["name", "kind", "size", "pose"], ["rgba"])
            name = r.name(d["name"], join_path(p, "name"))
            claim(name, join_path(p, "name"))
            kind = r.choice(d["kind"], join_path(p, "kind"), FIXTURE_KINDS)
            size = r.size(d["size"], join_path(p, "size"))
            check_kind_size(r, kind, size, join_path(p, "size"))
            pose = r.pose(d["pose"], join_path(p, "pose"))
            rgba = r.rgba(d["rgba"], join_path(p, "rgba")) if "rgba" in d else DEFAULT_RGBA[kind]
            fixtures.append(Fixture(name, kind, size, pose, rgba))
    else:
        fixtures = [default_table()]
        claim("table", "fixtures (default)")
    fixture_by_name = {f.name: f for f in fixtures}

    # locations
    locations: list[Location] = []
    for i, raw in enumerate(r.array(top.get("locations", []), "locations")):
        p = join_path("locations", i)
        d = r.obj(raw, p, ["name", "kind", "centre", "size"], ["rgba", "on"])
        name = r.name(d["name"], join_path(p, "name"))
        claim(name, join_path(p, "name"))
        kind = r.choice(d["kind"], join_path(p, "kind"), LOCATION_KINDS)
        centre = r.numbers(d["centre"], join_path(p, "centre"), 2, "numbers (x, y)", low=-MAX_COORDINATE, high=MAX_COORDINATE)
        size = r.size(d["size"], join_path(p, "size"))
        if kind in ("plate", "bowl") and not math.isclose(size[0], size[1]):
            raise r.fail(join_path(p, "size"), f"expected equal x and y extents (the diameter) for a {kind}, got {list(size)}")
        check_kind_size(r, kind, size, join_path(p, "size"))
        on = r.name(d.get("on", "table"), join_path(p, "on"))
        if on not in fixture_by_name:
            raise r.fail(join_path(p, "on"), f"expected the name of a fixture ({', '.join(fixture_by_name)}), got {on!r}")
        support = fixture_by_name[on]
        if not support.contains_xy(*centre):
            raise r.fail(join_path(p, "centre"), f"expected a point over fixture {on!r}, got {list(centre)}")
        rgba = r.rgba(d["rgba"], join_path(p, "rgba")) if "rgba" in d else DEFAULT_RGBA[kind]
        locations.append(Location(name, kind, pair(centre), size, rgba, on, support.top_z))
    location_by_name = {loc.name: loc for loc in locations}

    # items
    items: list[Item] = []
    for i, raw in enumerate(r.array(top.get("items", []), "items")):
        p = join_path("items", i)
        d = r.obj(raw, p, ["name", "kind", "shape", "size", "pose", "on"], ["rgba", "parts"])
        name = r.name(d["name"], join_path(p, "name"))
        if name.endswith("_slices"):
            raise r.fail(join_path(p, "name"), "names ending in '_slices' are reserved for the slices of a food")
        claim(name, join_path(p, "name"))
        kind = r.choice(d["kind"], join_path(p, "kind"), ITEM_KINDS)
        shape = r.choice(d["shape"], join_path(p, "shape"), ITEM_SHAPES)
        size = r.size(d["size"], join_path(p, "size"))
        check_shape(r, shape, size, join_path(p, "size"))
        pose = r.pose(d["pose"], join_path(p, "pose"))
        on = r.name(d["on"], join_path(p, "on"))
        if on not in location_by_name and on not in fixture_by_name:
            options = ", ".join(list(location_by_name) + list(fixture_by_name))
            raise r.fail(join_path(p, "on"), f"expected the name of a location or fixture ({options}), got {on!r}")
        rgba = r.rgba(d["rgba"], join_path(p, "rgba")) if "rgba" in d else DEFAULT_RGBA.get(name, DEFAULT_RGBA[kind])
        parts: list[Part] = []
        for k, raw_part in enumerate(r.array(d.get("parts", []), join_path(p, "parts"), max_len=8)):
            pp = join_path(join_path(p, "parts"), k)
            dp = r.obj(raw_part, pp, ["shape", "size", "offset"], ["rgba"])
            pshape = r.choice(dp["shape"], join_path(pp, "shape"), ITEM_SHAPES)
            psize = r.size(dp["size"], join_path(pp, "size"))
            check_shape(r, pshape, psize, join_path(pp, "size"))
            offset = r.numbers(dp["offset"], join_path(pp, "offset"), 3, low=-MAX_OFFSET, high=MAX_OFFSET)
            prgba = r.rgba(dp["rgba"], join_path(pp, "rgba")) if "rgba" in dp else rgba
            parts.append(Part(pshape, psize, triple(offset), prgba))
        item = Item(name, kind, shape, size, rgba, pose, on, tuple(parts))
        check_support(r, item, p, location_by_name, fixture_by_name)
        items.append(item)

    check_geometry(r, robots, robot_paths, fixtures, locations, items)
    scene = Scene(top["name"], tuple(robots), tuple(fixtures), tuple(locations), tuple(items), description)
    check_initial_state(r, scene, robot_paths)
    return scene
