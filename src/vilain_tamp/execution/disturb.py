"""Seeded disturbances: the ways the world departs from the optimistic plan (paper Section V-D).

`--disturb KIND=VALUE,...` (units):
- `pose_noise=S`   metres: each food's true starting position is off the scene the plan was made
                   in by a Gaussian horizontal offset of standard deviation S (clipped at 2 S);
                   tools stay where their holder's slot puts them;
- `obs_noise=S`    metres: Gaussian noise of standard deviation S on every depth pixel the camera
                   measures (a depth sensor's noise);
- `slice_shift=D`  metres: the slicing skill pushes the slices D in a random horizontal direction
                   (object displacement during slicing, the paper's most frequent failure; also
                   spelled `slice_displacement`);
- `grasp_slip=P`   probability 0..1: each grasp slips with probability P: the finger pads turn
                   slippery (friction 0.01) and the grasp assist is withheld, until the gripper opens;
- `move=D`         metres: before plan step `move_at` (default 1) an object is displaced D in a
                   random horizontal direction, as if someone moved it between two segments;
- `move_at=N`      the 1-based plan step before which `move` happens;
- `move_object=X`  the object moved (default: the object that step manipulates);
- `move_to=L`      instead of a random direction, the object is put down at the middle of location
                   L (someone moved it onto another place: the plan's facts no longer hold).
Kinds may be written with hyphens (`slice-displacement=0.04`). All draws come from one generator
seeded by the executor's seed, so a run is reproducible.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from vilain_tamp.errors import InputError

__all__ = ["Disturbances", "DisturbanceEvent", "parse_disturbances", "canonical_kind", "NO_DISTURBANCES",
           "SLIP_FRICTION", "FLOAT_KINDS"]

SLIP_FRICTION = 0.01
FLOAT_KINDS = _FLOATS = {"pose_noise": (0.0, 0.2), "obs_noise": (0.0, 0.05), "slice_shift": (0.0, 0.3),
           "grasp_slip": (0.0, 1.0), "move": (0.0, 0.5)}
#: other names of a kind (the issue's and the paper's word for the slicing displacement)
ALIASES = {"slice_displacement": "slice_shift"}


@dataclass(frozen=True)
class Disturbances:
    pose_noise: float = 0.0
    obs_noise: float = 0.0
    slice_shift: float = 0.0
    grasp_slip: float = 0.0
    move: float = 0.0
    move_at: int = 1
    move_object: str | None = None
    move_to: str | None = None

    @property
    def any(self) -> bool:
        return any((self.pose_noise, self.obs_noise, self.slice_shift, self.grasp_slip, self.move, self.move_to))

    def to_dict(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items()}

    def text(self) -> str:
        """The settings in `--disturb` syntax, defaults left out ("none" for no disturbance)."""
        default = Disturbances()
        parts = [f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in self.__dict__.items()
                 if v != getattr(default, k) and (k not in ("move_at", "move_object") or self.move > 0 or self.move_to)]
        return ",".join(parts) or "none"


NO_DISTURBANCES = Disturbances()


@dataclass
class DisturbanceEvent:
    """A disturbance that happened: kind, the object, when (simulated s), and its values."""

    kind: str
    name: str
    sim_time: float
    values: dict[str, Any] = field(default_factory=dict)


def parse_disturbances(text: str | None) -> Disturbances:
    """Read `KIND=VALUE,...` (see the module docstring) or `none`; InputError names the bad part."""
    out = Disturbances()
    if not text or not text.strip() or text.strip().lower() == "none":  # "none": what `Disturbances.text` writes
        return out
    numbers: dict[str, float] = {}  # kind -> its size, the last one given
    names: dict[str, str] = {}  # move_object, move_to -> the name given
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        key, sep, value = part.partition("=")
        key, value = canonical_kind(key), value.strip()
        if not sep or not value:
            raise InputError(f"expected KIND=VALUE, got {part!r}", where="--disturb")
        if key in _FLOATS:
            try:
                number = float(value)
            except ValueError:
                raise InputError(f"{key} needs a number, got {value!r}", where="--disturb") from None
            low, high = _FLOATS[key]
            if not (low <= number <= high) or math.isnan(number):
                raise InputError(f"{key} must be between {low} and {high}, got {value}", where="--disturb")
            numbers[key] = number
        elif key == "move_at":
            if not value.isdigit() or int(value) < 1:
                raise InputError(f"move_at must be a plan step number from 1, got {value!r}", where="--disturb")
            out = replace(out, move_at=int(value))
        elif key in ("move_object", "move_to"):
            if not value.replace("_", "").isalnum():
                raise InputError(f"{key} must name a scene object, got {value!r}", where="--disturb")
            names[key] = value.lower()
        else:
            known = ", ".join(list(_FLOATS) + ["move_at", "move_object", "move_to"])
            raise InputError(f"unknown disturbance {key!r} (known: {known})", where="--disturb")
    return replace(out, pose_noise=numbers.get("pose_noise", out.pose_noise),
                   obs_noise=numbers.get("obs_noise", out.obs_noise),
                   slice_shift=numbers.get("slice_shift", out.slice_shift),
                   grasp_slip=numbers.get("grasp_slip", out.grasp_slip), move=numbers.get("move", out.move),
                   move_object=names.get("move_object", out.move_object), move_to=names.get("move_to", out.move_to))


def canonical_kind(name: str) -> str:
    """The kind a `--disturb` key names: hyphens read as underscores, aliases resolved."""
    key = name.strip().lower().replace("-", "_")
    return ALIASES.get(key, key)


def horizontal(rng: np.random.Generator, distance: float) -> np.ndarray:
    """A horizontal offset of length `distance` in a random direction."""
    angle = float(rng.uniform(0.0, 2 * math.pi))
    return np.array([distance * math.cos(angle), distance * math.sin(angle), 0.0])


def gaussian_offset(rng: np.random.Generator, sigma: float) -> np.ndarray:
    """A horizontal Gaussian offset of standard deviation `sigma` per axis, clipped at 2 sigma."""
    if sigma <= 0:
        return np.zeros(3)
    xy = np.clip(rng.normal(0.0, sigma, 2), -2 * sigma, 2 * sigma)
    return np.array([xy[0], xy[1], 0.0])
