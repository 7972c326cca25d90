"""Where the plates and the bowl stand in a generated scene: the benchmark's layouts, or a sampled one.

NEAR and FAR are spec.py's (in FAR, plate is only a_bot's and plate2 only b_bot's). A sampled
layout jitters the three within the part of the table right of the tray that the arms reach
(x 0.39 to 0.47; the plates 0.20 to 0.35 m either side of the middle, the bowl within 3 cm of it),
clear of the tray and of each other, so the scene reader accepts it; which arm then reaches
which plate is for the ground truth's reachability checks to say.
"""

from __future__ import annotations

import numpy as np

from vilain_tamp.benchmark.catalogue import LOCATION_SIZES
from vilain_tamp.benchmark.spec import FAR, NEAR

LAYOUTS = ("near", "far", "sampled")
FIXED = {"near": NEAR, "far": FAR}
PLATE_X = (0.39, 0.47)
PLATE_Y = (0.20, 0.35)  # |y| of a plate's centre
BOWL_X = (0.42, 0.47)
BOWL_Y = 0.03
_GAP = 0.005  # between a plate's rim and the bowl's


def _uniform(rng: np.random.Generator, low: float, high: float) -> float:
    return round(float(rng.uniform(low, high)), 3)


def sampled_layout(rng: np.random.Generator, bowl_diameter: float) -> dict[str, tuple[float, float]]:
    """Plate, plate2 and bowl jittered within the reachable workspace, none touching another."""
    bowl = (_uniform(rng, *BOWL_X), _uniform(rng, -BOWL_Y, BOWL_Y))
    gap = bowl_diameter / 2 + LOCATION_SIZES["plate"][0] / 2 + _GAP
    plate_y = _uniform(rng, PLATE_Y[0], PLATE_Y[1])
    plate2_y = _uniform(rng, PLATE_Y[0], PLATE_Y[1])
    return {"plate": (_uniform(rng, *PLATE_X), round(min(-plate_y, bowl[1] - gap), 3)),
            "plate2": (_uniform(rng, *PLATE_X), round(max(plate2_y, bowl[1] + gap), 3)),
            "bowl": bowl}


def draw_layout(rng: np.random.Generator, allowed: tuple[str, ...] = LAYOUTS,
                bowl_diameter: float = LOCATION_SIZES["bowl"][0]) -> tuple[str, dict[str, tuple[float, float]]]:
    """One of the `allowed` layouts, uniformly, with its locations. A bowl wider than the kitchen's
    does not fit between NEAR's plates, so NEAR is not drawn for it."""
    if bowl_diameter > LOCATION_SIZES["bowl"][0]:
        allowed = tuple(name for name in allowed if name != "near") or ("far",)
    name = allowed[int(rng.integers(len(allowed)))]
    if name == "sampled":
        return name, sampled_layout(rng, bowl_diameter)
    return name, dict(FIXED[name])
