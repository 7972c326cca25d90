"""A world state as plain data, so a record can carry the world a failed stage started from.

The motion search knows, for every stage that failed, the world it was asked to extend; the
episode page and the viewer draw the failure in that world. Storing it with the feedback lets
them draw from the record alone instead of planning the attempt again. `world/state.py` turns a
`WorldState` into a `WorldSnapshot` and back (with the kitchen model, which is not data); this
module only holds the values and reads them strictly at the file boundary: a record is input,
so every field is checked and a bad one is a ValueError saying where, what was expected and
what was found.

Poses are 4 x 4 row lists, not position and quaternion, so a state read back is the state that
was written, to the bit (JSON writes a float's shortest exact form).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

__all__ = ["HeldObject", "Matrix", "WorldSnapshot"]

#: a homogeneous transform, four rows of four numbers
Matrix = tuple[tuple[float, float, float, float], ...]
JOINTS_PER_ARM = 6


@dataclass(frozen=True)
class HeldObject:
    """An object an arm holds: the arm, and the object's pose in that arm's TCP frame."""

    robot: str
    tcp_T_object: Matrix


@dataclass(frozen=True)
class WorldSnapshot:
    """Joint values and gripper openings per arm, the world pose and support of every free object,
    the held objects, the present objects, extra allowed-collision pairs and fixtured objects."""

    joints: Mapping[str, tuple[float, ...]]
    grippers: Mapping[str, float]
    poses: Mapping[str, Matrix]
    supports: Mapping[str, str] = field(default_factory=dict)
    attachments: Mapping[str, HeldObject] = field(default_factory=dict)
    present: tuple[str, ...] = ()  # sorted
    allowed: tuple[tuple[str, ...], ...] = ()  # each pair sorted (one name when a body may touch itself), sorted
    fixtured: Mapping[str, str] = field(default_factory=dict)  # object -> the arm holding it down

    def to_dict(self) -> dict[str, Any]:
        """The snapshot as plain JSON, keys sorted so that equal snapshots write equal text."""
        return {
            "joints": {robot: list(q) for robot, q in sorted(self.joints.items())},
            "grippers": dict(sorted(self.grippers.items())),
            "poses": {name: [list(row) for row in pose] for name, pose in sorted(self.poses.items())},
            "supports": dict(sorted(self.supports.items())),
            "attachments": {name: {"robot": held.robot, "tcp_T_object": [list(row) for row in held.tcp_T_object]}
                            for name, held in sorted(self.attachments.items())},
            "present": sorted(self.present),
            "allowed": sorted(list(pair) for pair in self.allowed),
            "fixtured": dict(sorted(self.fixtured.items())),
        }

    @staticmethod
    def from_dict(data: Any, where: str = "moment") -> "WorldSnapshot":
        """The snapshot `to_dict` wrote; anything else is a ValueError naming `where` in the record."""
        fields_ = _mapping(data, where)
        unknown = sorted(set(fields_) - _FIELDS)
        if unknown:
            raise ValueError(f"{where}: unknown field {unknown[0]!r} (expected {', '.join(sorted(_FIELDS))})")
        for name in ("joints", "grippers", "poses"):
            if name not in fields_:
                raise ValueError(f"{where}: missing field {name!r}")
        joints = {robot: _numbers(q, JOINTS_PER_ARM, f"{where}.joints.{robot}")
                  for robot, q in _mapping(fields_["joints"], f"{where}.joints").items()}
        grippers = {robot: _number(v, f"{where}.grippers.{robot}")
                    for robot, v in _mapping(fields_["grippers"], f"{where}.grippers").items()}
        poses = {name: _matrix(pose, f"{where}.poses.{name}")
                 for name, pose in _mapping(fields_["poses"], f"{where}.poses").items()}
        supports = {name: _name(on, f"{where}.supports.{name}")
                    for name, on in _mapping(fields_.get("supports", {}), f"{where}.supports").items()}
        attachments = {name: _held(held, f"{where}.attachments.{name}")
                       for name, held in _mapping(fields_.get("attachments", {}), f"{where}.attachments").items()}
        fixtured = {name: _name(robot, f"{where}.fixtured.{name}")
                    for name, robot in _mapping(fields_.get("fixtured", {}), f"{where}.fixtured").items()}
        present = tuple(sorted(_name(n, f"{where}.present[{i}]")
                               for i, n in enumerate(_list(fields_.get("present", []), f"{where}.present"))))
        allowed = tuple(sorted(_pair(p, f"{where}.allowed[{i}]")
                               for i, p in enumerate(_list(fields_.get("allowed", []), f"{where}.allowed"))))
        return WorldSnapshot(joints, grippers, poses, supports, attachments, present, allowed, fixtured)


_FIELDS = {"joints", "grippers", "poses", "supports", "attachments", "present", "allowed", "fixtured"}


def _shown(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _mapping(value: Any, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ValueError(f"{where}: expected an object, got {_shown(value)}")
    for key in value:
        if not isinstance(key, str) or not key:
            raise ValueError(f"{where}: expected names as keys, got {_shown(key)}")
    return value


def _list(value: Any, where: str) -> list[Any]:
    if not isinstance(value, list):
        raise ValueError(f"{where}: expected a list, got {_shown(value)}")
    return value


def _name(value: Any, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"{where}: expected a name, got {_shown(value)}")
    return value


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{where}: expected a finite number, got {_shown(value)}")
    return float(value)


def _numbers(value: Any, count: int, where: str) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != count:
        raise ValueError(f"{where}: expected a list of {count} finite numbers, got {_shown(value)}")
    return tuple(_number(v, f"{where}[{i}]") for i, v in enumerate(value))


def _matrix(value: Any, where: str) -> Matrix:
    if not isinstance(value, list) or len(value) != 4:
        raise ValueError(f"{where}: expected a 4 x 4 list of finite numbers, got {_shown(value)}")
    rows = tuple(_numbers(row, 4, f"{where}[{i}]") for i, row in enumerate(value))
    return tuple((row[0], row[1], row[2], row[3]) for row in rows)


def _held(value: Any, where: str) -> HeldObject:
    data = _mapping(value, where)
    if set(data) != {"robot", "tcp_T_object"}:
        raise ValueError(f"{where}: expected the fields 'robot' and 'tcp_T_object', got {sorted(data)}")
    return HeldObject(_name(data["robot"], f"{where}.robot"), _matrix(data["tcp_T_object"], f"{where}.tcp_T_object"))


def _pair(value: Any, where: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not 1 <= len(value) <= 2:
        raise ValueError(f"{where}: expected a list of one or two body names, got {_shown(value)}")
    return tuple(sorted(_name(n, f"{where}[{i}]") for i, n in enumerate(value)))
