"""Parts the benchmark scenes are composed from: foods, locations and the fixed kitchen.

Food sizes are rounded from typical produce (an apple about 7.5 cm across, a cucumber about
21 cm long); the fixed layout follows DESIGN.md section 5.
"""

from __future__ import annotations

from typing import Any

# name -> (shape, full extents x y z); elongated foods lie along their local x axis.
FOODS: dict[str, tuple[str, tuple[float, float, float]]] = {
    "apple": ("sphere", (0.075, 0.075, 0.075)),
    "tomato": ("ellipsoid", (0.066, 0.066, 0.056)),
    "orange": ("sphere", (0.07, 0.07, 0.07)),
    "lemon": ("ellipsoid", (0.08, 0.055, 0.055)),
    "potato": ("ellipsoid", (0.09, 0.06, 0.05)),
    "cucumber": ("capsule", (0.21, 0.045, 0.045)),
    "carrot": ("capsule", (0.17, 0.034, 0.034)),
    "eggplant": ("capsule", (0.19, 0.06, 0.06)),
    "banana": ("capsule", (0.18, 0.035, 0.035)),
}

# Placement locations that vary between problems: name -> (kind, size). Centres are chosen per problem.
#: The dinner plates are 0.206 m across: the median of 31 estimates from the authors' photos
#: (omron-sinicx/ViLaIn-TAMP, jeremy_dev, data/vilain_tamp_data/cooking; measured by `dataset import`
#: against the tray and the cutting board, 0.203 to 0.214 m). The bowl is 0.16 m: their 29 estimates
#: give a median of 0.161 m (0.156 to 0.165), the same within the estimate's error.
LOCATION_SIZES = {"plate": ((0.206, 0.206, 0.015)), "bowl": ((0.16, 0.16, 0.06))}

# Surfaces items stand on (z of the surface), matching world/scene/__init__.py's conventions.
_SURFACE = {"tray": 0.78, "cutting_board": 0.79, "plate": 0.785, "bowl": 0.78}

ROBOTS: list[dict[str, Any]] = [  # scene-file fragments (docs/scene-format.md), as JSON reads them
    {"name": "a_bot", "model": "ur5e", "base": {"xyz": [0.0, -0.527, 0.75], "yaw": 1.570796}},
    {"name": "b_bot", "model": "ur5e", "base": {"xyz": [0.0, 0.525, 0.75], "yaw": -1.570796}},
]
TABLE: dict[str, Any] = {"name": "table", "kind": "table", "size": [1.2, 0.9, 0.77], "pose": {"xyz": [0.0, 0.0, 0.385]}}
FIXED_LOCATIONS: list[dict[str, Any]] = [
    {"name": "tray", "kind": "tray", "centre": [0.14, 0.0], "size": [0.28, 0.4, 0.03]},
    {"name": "cutting_board", "kind": "board", "centre": [-0.12, 0.035], "size": [0.2, 0.3, 0.02]},
    {"name": "knife_holder", "kind": "holder", "centre": [-0.3, 0.35], "size": [0.1, 0.08, 0.06]},
]
KNIFE: dict[str, Any] = {
    "name": "knife", "kind": "tool", "shape": "box", "size": [0.1, 0.022, 0.028], "rgba": [0.1, 0.1, 0.1, 1.0],
    "pose": {"xyz": [-0.3, 0.44, 0.8], "yaw": 1.570796}, "on": "knife_holder",
    "parts": [
        {"shape": "box", "size": [0.13, 0.0025, 0.032], "offset": [-0.115, 0.0, 0.0], "rgba": [0.8, 0.82, 0.85, 1.0]},
        {"shape": "box", "size": [0.008, 0.03, 0.036], "offset": [-0.046, 0.0, 0.0], "rgba": [0.55, 0.56, 0.6, 1.0]},
    ],
}


def location_kind(name: str) -> str:
    return "bowl" if name.startswith("bowl") else "plate"


def surface_of(location: str) -> float:
    if location in _SURFACE:
        return _SURFACE[location]
    return _SURFACE[location_kind(location)]


def food_item(name: str, on: str, xy: tuple[float, float], yaw: float = 0.0,
              size: tuple[float, float, float] | None = None) -> dict[str, Any]:
    """The food `name` standing on `on`, of its catalogue size unless `size` says otherwise."""
    shape, usual = FOODS[name]
    size = size or usual
    z = surface_of(on) + size[2] / 2 + 0.0005
    return {"name": name, "kind": "food", "shape": shape, "size": list(size),
            "pose": {"xyz": [xy[0], xy[1], round(z, 4)], "yaw": yaw}, "on": on}


def location(name: str, centre: tuple[float, float], size: tuple[float, float, float] | None = None) -> dict[str, Any]:
    kind = location_kind(name)
    return {"name": name, "kind": kind, "centre": list(centre), "size": list(size or LOCATION_SIZES[kind])}


def obstacle(name: str, size: tuple[float, float, float], xy: tuple[float, float]) -> dict[str, Any]:
    """A box standing on the table (a jar, a stack of boxes): a fixture the arms must move around."""
    return {"name": name, "kind": "box", "size": list(size), "pose": {"xyz": [xy[0], xy[1], round(0.77 + size[2] / 2, 4)]},
            "rgba": [0.55, 0.45, 0.65, 1.0]}


def scene_dict(name: str, description: str, locations: dict[str, tuple[float, float]],
               foods: list[tuple[str, str, tuple[float, float], float]],
               obstacles: tuple[tuple[str, tuple[float, float, float], tuple[float, float]], ...] = (),
               homes: dict[str, tuple[float, ...]] | None = None,
               sizes: dict[str, tuple[float, float, float]] | None = None) -> dict[str, Any]:
    """A whole scene: the fixed kitchen, the given plates and bowls (of their usual size unless
    `sizes` says otherwise), the foods and the knife; optionally boxes on the table and arms
    parked somewhere other than their usual home."""
    robots = [dict(r, home=list(homes[r["name"]])) if homes and r["name"] in homes else r for r in ROBOTS]
    return {
        "format": 1,
        "name": name,
        "description": description,
        "robots": robots,
        "fixtures": [TABLE] + [obstacle(n, size, xy) for n, size, xy in obstacles],
        "locations": FIXED_LOCATIONS + [location(n, c, (sizes or {}).get(n)) for n, c in locations.items()],
        "items": [food_item(n, on, xy, yaw) for n, on, xy, yaw in foods] + [KNIFE],
    }
