"""Where one item was perceived (`PerceivedPose`): made by perception from detector boxes and
depth (perception/perceived_scene.py), said in motion feedback, kept in a TAMP call's `Stats`
and written in episode.json (an attempt's `stats.perceived_poses`, docs/episode-record.md).

It lives in the contract because it crosses layers: perception makes it, the pipeline stores it,
the CLI and the benchmarks read it. In JSON it has the keys it always had; reading is strict.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from vilain_tamp.contract.measures import read_floats, read_text, read_whole

__all__ = ["PerceivedPose"]

#: The record keeps positions and errors to a tenth of a millimetre.
_DIGITS = 4


@dataclass(frozen=True)
class PerceivedPose:
    """Where one item was perceived: centre, support, how many points said so, and the truth's offset."""

    name: str
    xyz: tuple[float, float, float]
    support: str
    points: int
    error_m: float  # |perceived - true| in x, y (for the record: the planner never sees it)
    note: str

    def sentence(self) -> str:
        """The words feedback uses for it."""
        x, y, _ = self.xyz
        return f"the {self.name} was perceived at ({x:.3f}, {y:.3f}) on {self.support}"

    def as_recorded(self) -> "PerceivedPose":
        """The pose as the record keeps it (rounded as `to_dict` writes it), so a record read back
        equals the one written."""
        x, y, z = (round(v, _DIGITS) for v in self.xyz)
        return replace(self, xyz=(x, y, z), error_m=round(self.error_m, _DIGITS))

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "xyz": [round(v, _DIGITS) for v in self.xyz], "support": self.support,
                "points": self.points, "error_m": round(self.error_m, _DIGITS), "note": self.note}

    @staticmethod
    def from_dict(data: Any, where: str = "perceived_pose") -> "PerceivedPose":
        """The record `to_dict` wrote; anything else is a ValueError naming the key below `where`
        and what was expected."""
        if not isinstance(data, dict):
            raise ValueError(f"{where}: expected an object (name, xyz, support, points, error_m, note), "
                             f"got {type(data).__name__}")
        missing = [key for key in _KEYS if key not in data]
        if missing:
            raise ValueError(f"{where}: missing {', '.join(missing)} (a perceived pose has {', '.join(_KEYS)})")
        xyz = read_floats(data["xyz"], f"{where}.xyz", 3)
        points = read_whole(data["points"], f"{where}.points")
        error = data["error_m"]
        if isinstance(error, bool) or not isinstance(error, (int, float)) or not math.isfinite(error) or error < 0:
            raise ValueError(f"{where}.error_m: expected a distance in metres (a finite number >= 0), got {error!r}")
        if xyz is None or points is None:
            raise ValueError(f"{where}: xyz and points must not be null")
        return PerceivedPose(_text(data["name"], f"{where}.name"), (xyz[0], xyz[1], xyz[2]),
                             _text(data["support"], f"{where}.support"), points, float(error),
                             _text(data["note"], f"{where}.note"))


_KEYS = ("name", "xyz", "support", "points", "error_m", "note")


def _text(value: Any, where: str) -> str:
    text = read_text(value, where)
    if text is None:
        raise ValueError(f"{where}: expected text, got null")
    return text
