"""Failures of the motion level, stored as data.

Every stage records each failed attempt as a `Failure`; feedback text (for people and for the
language model) is rendered from these records and never parsed back.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

# The kinds a stage may report. Kept as plain strings so records stay JSON-friendly.
FAILURE_KINDS = (
    "no_grasp",  # no grasp candidate could be generated for the object
    "no_place_pose",  # no free, stable pose inside the target location's region
    "no_ik",  # the pose is out of the arm's reach (no analytic IK solution)
    "collision",  # every IK solution / waypoint collides; `collisions` names the pairs
    "cartesian_incomplete",  # a straight-line motion stopped part-way
    "no_path",  # transit: neither interpolation nor RRT-Connect found a path
    "skill_pose_infeasible",  # a learned skill's start or end pose is unreachable or colliding
    "unknown_object",  # the action names something the scene does not have
    "precondition",  # the scene contradicts what the action needs (e.g. nothing grasped)
    "state_mismatch",  # the step's arguments contradict the world (`details`: object, expected, actual)
    "does_not_fit",  # the object's footprint fits the location in no orientation (`details`: sizes)
    "validation",  # the dense replay of a finished solution found a violation (a planner bug)
    "budget",  # time or attempt budget ran out
)


@dataclass(frozen=True)
class Failure:
    """One failed attempt of one stage."""

    stage_path: tuple[str, ...]
    kind: str
    comment: str
    robot: str | None = None
    objects: tuple[str, ...] = ()
    collisions: tuple[tuple[str, str], ...] = ()
    stage_type: str = ""
    details: dict[str, Any] = field(default_factory=dict, compare=False, hash=False)

    def to_dict(self) -> dict[str, Any]:
        return {
            "stage_path": list(self.stage_path),
            "stage_type": self.stage_type,
            "kind": self.kind,
            "robot": self.robot,
            "objects": list(self.objects),
            "collisions": [list(pair) for pair in self.collisions],
            "comment": self.comment,
            "details": dict(self.details),
        }

    @staticmethod
    def from_dict(data: dict[str, Any]) -> "Failure":
        return Failure(
            stage_path=tuple(data["stage_path"]),
            kind=data["kind"],
            comment=data.get("comment", ""),
            robot=data.get("robot"),
            objects=tuple(data.get("objects", ())),
            collisions=tuple(tuple(pair) for pair in data.get("collisions", ())),  # type: ignore[misc]
            stage_type=data.get("stage_type", ""),
            details=dict(data.get("details", {})),
        )


def collision_comment(pairs: tuple[tuple[str, str], ...]) -> str:
    """The MTC-style comment for a set of colliding pairs."""
    if not pairs:
        return "Collision"
    a, b = pairs[0]
    more = f" (and {len(pairs) - 1} more pair{'s' if len(pairs) > 2 else ''})" if len(pairs) > 1 else ""
    return f"Collision between '{a}' and '{b}'{more}"
