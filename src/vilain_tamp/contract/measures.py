"""What a failed stage measured, as typed records: the parts of a failure other layers decide by.

The motion level measures why an object does not rest at its target (`FitMeasure`), what the
world holds where a step assumed something else (`StateMismatch`), and the poses and
configurations a geometric stage did not reach; the task planner reports what is wrong with a
problem (`contract/issues.py`). The reviser, the episode page and the viewer read these fields, never
keys of a free dict. In a record's JSON they stay where they always were, as keys of the
failure's or the feedback's `details` (docs/episode-record.md); `read_*` below read those keys
back and refuse a malformed part with a ValueError naming it (what, where, what was expected).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

__all__ = ["FitMeasure", "Pose", "StateMismatch", "read_floats", "read_pose", "read_text", "read_texts", "read_whole"]

#: A 4 x 4 homogeneous transform, row by row.
Pose = tuple[tuple[float, float, float, float], ...]


@dataclass(frozen=True)
class FitMeasure:
    """Why a released object does not rest at its target: the target, the object's outline
    (largest first, metres), the room the target has (when measured), what stands there already,
    and whether it is the others that leave no room."""

    location: str | None = None
    object_extent: tuple[float, ...] = ()
    usable_extent: tuple[float, ...] = ()
    occupied_by: tuple[str, ...] = ()
    no_room: bool = False

    #: The keys of `details` this measure is written under.
    KEYS = ("location", "object_extent", "usable_extent", "occupied_by", "no_room")

    def to_details(self) -> dict[str, Any]:
        out: dict[str, Any] = {"location": self.location, "object_extent": list(self.object_extent)}
        if self.usable_extent:
            out["usable_extent"] = list(self.usable_extent)
        out["occupied_by"] = list(self.occupied_by)
        if self.no_room:
            out["no_room"] = True
        return out

    @staticmethod
    def from_details(details: Mapping[str, Any], where: str) -> "FitMeasure | None":
        """The measure stored in `details` (None when it holds none of its keys)."""
        if not any(key in details for key in FitMeasure.KEYS):
            return None
        no_room = details.get("no_room", False)
        if not isinstance(no_room, bool):
            raise ValueError(f"{where}.no_room: expected true or false, got {no_room!r}")
        return FitMeasure(read_text(details.get("location"), f"{where}.location"),
                          read_floats(details.get("object_extent"), f"{where}.object_extent") or (),
                          read_floats(details.get("usable_extent"), f"{where}.usable_extent") or (),
                          read_texts(details.get("occupied_by"), f"{where}.occupied_by"), no_room)


@dataclass(frozen=True)
class StateMismatch:
    """What a step assumed about one object (or arm), `expected`, and what the world holds,
    `actual`, in words for people; and the same as symbols for whoever corrects the problem: the
    location the step assumes and the one the object stands on (None when held or absent), the
    arm that holds or fixtures it and how (`hold`: "held" or "fixtured"), whether it is there."""

    object: str
    expected: str
    actual: str
    expected_on: str | None = None
    actual_on: str | None = None
    holder: str | None = None
    hold: str | None = None
    present: bool = True

    KEYS = ("object", "expected", "actual", "expected_on", "actual_on", "holder", "hold", "present")

    def to_details(self) -> dict[str, Any]:
        out: dict[str, Any] = {"object": self.object, "expected": self.expected, "actual": self.actual}
        for key, value in (("expected_on", self.expected_on), ("actual_on", self.actual_on),
                           ("holder", self.holder), ("hold", self.hold)):
            if value is not None:
                out[key] = value
        if not self.present:
            out["present"] = False
        return out

    @staticmethod
    def from_details(details: Mapping[str, Any], where: str, default_object: str | None = None) -> "StateMismatch | None":
        """The mismatch stored in `details`: there is one when `actual` is there (None otherwise);
        `default_object` is the failure's first object, for records that did not name it."""
        if "actual" not in details:
            return None
        present = details.get("present", True)
        if not isinstance(present, bool):
            raise ValueError(f"{where}.present: expected true or false, got {present!r}")
        obj = read_text(details.get("object"), f"{where}.object") or default_object or ""
        return StateMismatch(obj, read_text(details.get("expected"), f"{where}.expected") or "",
                             read_text(details["actual"], f"{where}.actual") or "",
                             read_text(details.get("expected_on"), f"{where}.expected_on"),
                             read_text(details.get("actual_on"), f"{where}.actual_on"),
                             read_text(details.get("holder"), f"{where}.holder"),
                             read_text(details.get("hold"), f"{where}.hold"), present)


def read_text(value: Any, where: str) -> str | None:
    """A stored text (None when absent)."""
    if value is None or isinstance(value, str):
        return value
    raise ValueError(f"{where}: expected text, got {type(value).__name__} {value!r}")


def read_texts(value: Any, where: str) -> tuple[str, ...]:
    """A stored list of texts (empty when absent)."""
    if value is None:
        return ()
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
        raise ValueError(f"{where}: expected a list of names, got {value!r}")
    return tuple(value)


def read_floats(value: Any, where: str, length: int | None = None) -> tuple[float, ...] | None:
    """A stored list of finite numbers (None when absent); `length`, when given, is how many."""
    if value is None:
        return None
    if (not isinstance(value, (list, tuple)) or not all(_number(v) for v in value)
            or (length is not None and len(value) != length)):
        count = f"{length} " if length is not None else ""
        raise ValueError(f"{where}: expected a list of {count}finite numbers, got {value!r}")
    return tuple(float(v) for v in value)


def read_pose(value: Any, where: str) -> Pose | None:
    """A stored 4 x 4 pose, row by row (None when absent)."""
    if value is None:
        return None
    if not isinstance(value, (list, tuple)) or len(value) != 4:
        raise ValueError(f"{where}: expected a 4 x 4 pose (four rows of four numbers), got {value!r}")
    rows = tuple(read_floats(row, f"{where}[{i}]", 4) for i, row in enumerate(value))
    return tuple((r[0], r[1], r[2], r[3]) for r in rows if r is not None)


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def read_whole(value: Any, where: str) -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValueError(f"{where}: expected a whole number, got {value!r}")
    return value
