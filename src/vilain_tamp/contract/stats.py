"""What one TAMP call counted and timed: `Stats`, a record with its known fields, written to JSON
with the keys episode.json has always had (docs/episode-record.md, an attempt's `stats`).

Fields come in groups that a call has or has not: the task planner's (`planner_status`,
`planner_exit_code`, `planner_limit`, `plan_length`: only when Fast Downward ran), the motion
search's (`stage_attempts`, `collision_queries`, `budget_exhausted`, `stop_reason`: only when a
search ran), the per-action counts (`actions`), the dense replay's (`replay_s`, `replay_checks`,
`replay_covered`: only for a found solution), and `total_s`, `perceived_poses`, `reused_attempt`.
A group the call did not have is None here and absent from the JSON; within a group that is
there, None is written as null (no limit ended the planner, the search did not stop early).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Sequence

from vilain_tamp.contract.perceived_pose import PerceivedPose

__all__ = ["ActionStats", "Stats", "Times"]


@dataclass(frozen=True)
class ActionStats:
    """The search's counts for one plan step's container."""

    name: str  # the container, `<action>_<index>`
    action: str
    calls: int
    solutions: int
    time_s: float  # wall time spent inside the action's own stages

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "action": self.action, "calls": self.calls, "solutions": self.solutions,
                "time_s": self.time_s}

    @staticmethod
    def from_dict(data: dict[str, Any]) -> "ActionStats":
        return ActionStats(str(data.get("name", "")), str(data.get("action", "")), int(data.get("calls", 0)),
                           int(data.get("solutions", 0)), float(data.get("time_s", 0.0)))


#: The groups of fields written together, each by the field that says whether the call had it.
_GROUPS: dict[str, tuple[str, ...]] = {
    "planner_status": ("planner_status", "planner_exit_code", "planner_limit", "plan_length"),
    "stage_attempts": ("stage_attempts", "collision_queries", "budget_exhausted", "stop_reason"),
    "replay_s": ("replay_s", "replay_checks", "replay_covered"),
}


@dataclass(frozen=True)
class Stats:
    """The counts and times of one TAMP call (see the module docstring for which fields a call has).

    `other` keeps, as read, the keys of a record this version does not know (one written by
    another version), so that reading and writing a record again loses nothing."""

    task_planning_s: float = 0.0
    motion_planning_s: float = 0.0
    tp_attempts: int = 0  # Fast Downward calls
    mp_attempts: int = 0  # skeletons sent to the motion level
    planner_status: str | None = None
    planner_exit_code: int | None = None
    planner_limit: str | None = None  # the limit that ended Fast Downward, if one did
    plan_length: int | None = None
    stage_attempts: int | None = None
    collision_queries: int | None = None
    budget_exhausted: str | None = None  # why the search stopped early, as a sentence
    stop_reason: str | None = None  # the same as data (contract/budgets.py STOP_REASONS)
    actions: tuple[ActionStats, ...] | None = None
    replay_s: float | None = None
    replay_checks: int | None = None
    replay_covered: int | None = None
    total_s: float | None = None
    perceived_poses: tuple[PerceivedPose, ...] | None = None  # where the poses planned on were perceived
    reused_attempt: int | None = None  # the attempt whose result a revision that brought its problem back reused
    other: dict[str, Any] = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if self.actions is not None:
            object.__setattr__(self, "actions", tuple(self.actions))
        if self.perceived_poses is not None:
            object.__setattr__(self, "perceived_poses", tuple(self.perceived_poses))

    def to_dict(self, *, times: bool = True) -> dict[str, Any]:
        """The JSON form; `times=False` leaves out `task_planning_s` and `motion_planning_s` (an
        attempt writes them under `time`)."""
        data: dict[str, Any] = {}
        for name in _NAMES:
            if name in ("task_planning_s", "motion_planning_s") and not times:
                continue
            value = getattr(self, name)
            group = _GROUP_OF.get(name)
            if value is None and (group is None or getattr(self, group) is None):
                continue
            if name == "actions":
                value = [action.to_dict() for action in value]
            elif name == "perceived_poses":
                value = [pose.to_dict() for pose in value]
            data[name] = value
        return {**data, **{key: value for key, value in self.other.items() if key not in data}}

    @staticmethod
    def from_dict(data: dict[str, Any], where: str = "stats") -> "Stats":
        """The record `to_dict` wrote (any key may be missing; unknown ones go to `other`); a
        malformed perceived pose is a ValueError naming it below `where`."""
        known = {name: data[name] for name in _NAMES if name in data}
        if known.get("actions") is not None:
            known["actions"] = tuple(ActionStats.from_dict(a) for a in known["actions"])
        if known.get("perceived_poses") is not None:
            known["perceived_poses"] = _perceived_poses(known["perceived_poses"], f"{where}.perceived_poses")
        other = {key: value for key, value in data.items() if key not in _NAMES}
        return Stats(**known, other=other)


def _perceived_poses(data: Any, where: str) -> tuple[PerceivedPose, ...]:
    if not isinstance(data, list):
        raise ValueError(f"{where}: expected a list of perceived poses, got {type(data).__name__}")
    return tuple(PerceivedPose.from_dict(pose, f"{where}[{i}]") for i, pose in enumerate(data))


_NAMES = tuple(f.name for f in fields(Stats) if f.name != "other")
_GROUP_OF = {member: head for head, members in _GROUPS.items() for member in members}


@dataclass(frozen=True)
class Times:
    """Where the wall time of an attempt (model, task planning, motion planning) or of a whole
    episode (the same summed, and `total_s`, its wall time) went, in seconds."""

    model_s: float = 0.0
    task_planning_s: float = 0.0
    motion_planning_s: float = 0.0
    total_s: float | None = None  # an episode's wall time; None for an attempt

    def to_dict(self) -> dict[str, float]:
        """The JSON form (`time` of an episode record and of its attempts): the total first."""
        head = {} if self.total_s is None else {"total_s": self.total_s}
        return {**head, "model_s": self.model_s, "task_planning_s": self.task_planning_s,
                "motion_planning_s": self.motion_planning_s}

    @staticmethod
    def from_dict(data: Any, where: str = "time") -> "Times":
        """The record `to_dict` wrote (a missing time is 0; unknown keys are ignored); anything but
        an object of numbers is a ValueError naming `where` and the key."""
        if not isinstance(data, dict):
            raise ValueError(f"'{where}' must be an object of seconds, got {type(data).__name__}")
        values: dict[str, float] = {}
        for name in _TIME_NAMES:
            value = data.get(name)
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"'{where}.{name}' must be a number of seconds, got {value!r}")
            values[name] = float(value)
        return Times(**values)

    @staticmethod
    def summed(parts: Sequence["Times"], total_s: float) -> "Times":
        """An episode's times: its attempts' summed (to the microsecond), and its wall time."""
        def add(name: str) -> float:
            return round(sum((getattr(part, name) for part in parts), 0.0), 6)

        return Times(add("model_s"), add("task_planning_s"), add("motion_planning_s"), round(total_s, 6))


_TIME_NAMES = ("total_s", "model_s", "task_planning_s", "motion_planning_s")
