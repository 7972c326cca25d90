"""A generated problem while it is drawn, and placing its foods and boxes on the table.

The task sampler (tasks.py) and the traps (traps.py) fill in a `Draft`: the
layout, which foods there are, the goal's targets, supports some foods must stand on, boxes, arms
parked elsewhere, containers of another size. `place_foods` then stands every food on its support
at a drawn position inset from the support's edges by the food's footprint (in the tray, a food
the goal names by the room its grasp needs, so the fingers clear the walls), away from the foods
already placed (a few tries each), so most draws pass the scene reader's interpenetration check at
once; the reader still has the last word (the caller draws again).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from vilain_tamp.benchmark.catalogue import FIXED_LOCATIONS, FOODS, LOCATION_SIZES, location_kind
from vilain_tamp.benchmark.spec import HALF_PI
from vilain_tamp.world.robots import FINGER_THICKNESS, GRIPPER_OPEN

#: free parts of the table for distractor boxes: (xmin, xmax, ymin, ymax) of the box centre
BOX_REGIONS = ((-0.5, -0.36, -0.3, 0.2), (-0.18, 0.24, 0.26, 0.36), (-0.18, 0.24, -0.36, -0.26))
#: where a food may start, and how often (renormalised over the supports that are free)
START_WEIGHTS = {"tray": 0.7, "plate": 0.15, "plate2": 0.15, "cutting_board": 0.1}
_EDGE = 0.012  # clearance (m) from a region's edge or wall
_APART = 0.01  # clearance (m) between two foods' footprints
_TRIES = 30  # positions tried per food before the draw gives up
#: m from a grasp's middle to the outer face of an open finger (with 4 mm to spare): a food must stand
#: this far from the tray's walls and from its neighbours across the way it is grasped
GRIP = GRIPPER_OPEN / 2 + FINGER_THICKNESS + 0.004

Food = tuple[str, str, tuple[float, float], float]  # name, on, (x, y), yaw
Box = tuple[str, tuple[float, float, float], tuple[float, float]]  # name, full extents, (x, y)


@dataclass
class Draft:
    """What a problem's task and traps decided before its foods are placed."""

    task: str
    layout: str
    locations: dict[str, tuple[float, float]]
    #: every food of the scene, the goal's first
    foods: list[str]
    #: the foods the goal names (a prefix of `foods`)
    goal_foods: list[str]
    #: goal food -> where it goes (pick: At, serve: Served); empty for slice_food
    targets: dict[str, str] = field(default_factory=dict)
    #: food -> the support it must start on (a trap's, or an occupant's)
    supports: dict[str, str] = field(default_factory=dict)
    #: foods that may also start on the cutting board (a food to slice), besides the tray and the plates
    board_ok: tuple[str, ...] = ()
    obstacles: list[Box] = field(default_factory=list)
    homes: dict[str, tuple[float, ...]] = field(default_factory=dict)
    sizes: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    together: bool = False
    #: foods that stand toward their plate's rim rather than anywhere on it (an occupant leaving room)
    aside: tuple[str, ...] = ()
    #: what a reader is told of the problem (instruction.json's "traps")
    notes: list[str] = field(default_factory=list)
    #: the traps applied: (name, how) (generated.json)
    applied: list[tuple[str, str]] = field(default_factory=list)

    def trap(self, name: str, how: str) -> None:
        """Record that trap `name` was built, as `how` says (also a note for the reader)."""
        self.applied.append((name, how))
        self.notes.append(how)


def footprint(name: str, yaw: float) -> tuple[float, float]:
    """Half extents in x and y of a food's footprint turned by `yaw`."""
    ex, ey, _ = FOODS[name][1]
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    return (c * ex + s * ey) / 2, (s * ex + c * ey) / 2


def draw_yaw(rng: np.random.Generator, name: str) -> float:
    """0 for a sphere; else along x or y, give or take 0.3 rad."""
    if FOODS[name][0] == "sphere":
        return 0.0
    base = HALF_PI if rng.random() < 0.5 else 0.0
    return round(base + float(rng.uniform(-0.3, 0.3)), 3)


def grip_room(name: str, yaw: float) -> tuple[float, float]:
    """Half extents in x and y of what grasping a food from above needs: its footprint widened, across
    its length (or both ways, for a round food), to the open fingers' outer faces (GRIP from its middle)."""
    shape, (ex, ey, _) = FOODS[name]
    ex, ey = (max(ex, 2 * GRIP), max(ey, 2 * GRIP)) if shape == "sphere" else (ex, max(ey, 2 * GRIP))
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    return (c * ex + s * ey) / 2, (s * ex + c * ey) / 2


def regions(draft: Draft) -> dict[str, tuple[float, float, float, float]]:
    """Where a food may stand on each support: centre x, centre y, half usable x, half usable y
    (a bowl's is its centre only: an occupant stands in the middle of its floor)."""
    out = {}
    for loc in FIXED_LOCATIONS:
        if loc["name"] in ("tray", "cutting_board"):
            inset = 0.012 if loc["name"] == "tray" else 0.015
            out[loc["name"]] = (loc["centre"][0], loc["centre"][1], loc["size"][0] / 2 - inset, loc["size"][1] / 2 - inset)
    for name, (x, y) in draft.locations.items():
        if name.startswith("bowl"):
            out[name] = (x, y, 0.0, 0.0)
        else:
            size = draft.sizes.get(name, LOCATION_SIZES["plate"])
            out[name] = (x, y, size[0] / 2 - 0.03, size[1] / 2 - 0.03)
    return out


def _room(region: tuple[float, float, float, float], half: tuple[float, float], on: str) -> tuple[float, float] | None:
    """How far a food's centre may move from the region's centre (None: it does not fit)."""
    if on.startswith("bowl"):
        return 0.0, 0.0
    room_x, room_y = region[2] - half[0] - _EDGE, region[3] - half[1] - _EDGE
    return None if room_x < 0 or room_y < 0 else (room_x, room_y)


Placed = tuple[tuple[float, float], tuple[float, float], tuple[float, float]]  # centre, footprint, grip room


def _clear(xy: tuple[float, float], half: tuple[float, float], grip: tuple[float, float], placed: list[Placed]) -> bool:
    """Apart from every placed food by more than either's grasp needs."""
    def apart(axis: int, p: Placed) -> bool:
        need = max(grip[axis] + p[1][axis], half[axis] + p[2][axis]) + _APART
        return abs(xy[axis] - p[0][axis]) >= need

    return all(apart(0, p) or apart(1, p) for p in placed)


def _start(rng: np.random.Generator, options: list[str]) -> str:
    weights = np.array([START_WEIGHTS[o] for o in options])
    return options[int(rng.choice(len(options), p=weights / weights.sum()))]


def _needs(name: str, yaw: float, on: str, grasped: bool) -> tuple[float, float]:
    """The half extents a food needs on a support: a food the goal names needs its grasp's room inside
    the tray's walls; a bystander (which no plan need move) and any food elsewhere its footprint."""
    return grip_room(name, yaw) if on == "tray" and grasped else footprint(name, yaw)


def _toward_rim(rng: np.random.Generator, draft: Draft, name: str, on: str) -> tuple[float, float]:
    """A spot on a plate between 60 % and all of the way from its centre to where the food's
    footprint would touch its rim."""
    half = footprint(name, 0.0)
    cx, cy = draft.locations[on]
    radius = draft.sizes.get(on, LOCATION_SIZES[location_kind(on)])[0] / 2
    reach = max(half) if FOODS[name][0] == "sphere" else math.hypot(*half)
    far = max(0.0, radius - reach - 0.005)
    distance, angle = float(rng.uniform(0.6, 1.0)) * far, float(rng.uniform(0.0, 2 * math.pi))
    return round(cx + distance * math.cos(angle), 3), round(cy + distance * math.sin(angle), 3)


def _turned(yaw: float) -> float:
    """The yaw a quarter turn away (staying within the drawn range)."""
    return round(yaw + HALF_PI if yaw < HALF_PI / 2 else yaw - HALF_PI, 3)


def _fitting(areas: dict[str, tuple[float, float, float, float]], name: str, yaws: tuple[float, ...], grasped: bool,
             on: str) -> float | None:
    """The first of `yaws` at which `name` has room on `on`, or None."""
    return next((y for y in yaws if _room(areas[on], _needs(name, y, on, grasped), on) is not None), None)


def place_foods(rng: np.random.Generator, draft: Draft) -> tuple[Food, ...] | None:
    """Every food on its support (a drawn one unless the draft fixes it), turned a quarter if that is
    what fits; None when one finds no room."""
    areas = regions(draft)
    busy = set(draft.targets.values()) | {on for on in draft.supports.values() if on != "tray"}
    placed: dict[str, list[Placed]] = {}
    foods: list[Food] = []
    for name in draft.foods:
        drawn = draw_yaw(rng, name)
        grasped = name in draft.goal_foods
        yaws = (drawn,) if FOODS[name][0] == "sphere" else (drawn, _turned(drawn))
        fitting = partial(_fitting, areas, name, yaws, grasped)
        on = draft.supports.get(name)
        if on is None:
            options = [s for s in ("tray", "plate", "plate2") + (("cutting_board",) if name in draft.board_ok else ())
                       if s not in busy and fitting(s) is not None]  # the tray is busy only as a target
            if not options:
                return None
            on = _start(rng, options)
            if on != "tray":
                busy.add(on)
            yaw = fitting(on)
            assert yaw is not None  # every option fits
            room = _room(areas[on], _needs(name, yaw, on, grasped), on)
        else:
            yaw = fitting(on)
            if yaw is None and on in draft.locations:  # as spec.py does: a long food across a plate's middle
                yaw, room = drawn, (0.0, 0.0)
            elif yaw is None:
                return None
            else:
                room = _room(areas[on], _needs(name, yaw, on, grasped), on)
        assert room is not None  # `fitting` chose a yaw with room on `on`
        half = footprint(name, yaw)
        grip = grip_room(name, yaw) if grasped else half
        cx, cy = areas[on][:2]
        for _ in range(_TRIES):
            if name in draft.aside and on.startswith("plate"):
                xy = _toward_rim(rng, draft, name, on)
            else:
                xy = (round(cx + float(rng.uniform(-room[0], room[0])), 3), round(cy + float(rng.uniform(-room[1], room[1])), 3))
            if _clear(xy, half, grip, placed.get(on, [])):
                break
        else:
            return None
        placed.setdefault(on, []).append((xy, half, grip))
        foods.append((name, on, xy, yaw))
    return tuple(foods)


def draw_boxes(rng: np.random.Generator, k: int, obstacles: list[Box]) -> list[Box] | None:
    """`k` distractor boxes on free parts of the table, clear of the other boxes (None: no room found)."""
    out: list[Box] = []
    taken: list[Placed] = [((x, y), (size[0] / 2, size[1] / 2), (size[0] / 2, size[1] / 2)) for _, size, (x, y) in obstacles]
    for i in range(k):
        for _ in range(_TRIES):
            x0, x1, y0, y1 = BOX_REGIONS[int(rng.integers(len(BOX_REGIONS)))]
            size = (round(float(rng.uniform(0.04, 0.08)), 3), round(float(rng.uniform(0.04, 0.08)), 3),
                    round(float(rng.uniform(0.08, 0.2)), 3))
            xy = (round(float(rng.uniform(x0, x1)), 3), round(float(rng.uniform(y0, y1)), 3))
            half = (size[0] / 2, size[1] / 2)
            if _clear(xy, half, half, taken):
                break
        else:
            return None
        taken.append((xy, half, half))
        out.append((f"box_{i + 1}", size, xy))
    return out
