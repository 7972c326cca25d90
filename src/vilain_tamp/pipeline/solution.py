"""The trajectories of a verified solution as a JSON document kept beside the episode record.

So that a stored episode can be replayed or executed later without planning its motions again,
the record names a sidecar file (`EpisodeRecord.trajectories_file`, e.g. `trajectories.json`
beside `episode.json`) holding, per plan action, its stages in order: each stage's segment as
`motion.core.Segment.to_dict` writes it (the moving arm's joint waypoints, the gripper command and
the attach / detach / hold / release events, the contacts it was checked with), both arms' joints
before the action, and for a learned skill its start and end TCP poses. `read_solution` turns the
document back into plan steps and segments an executor runs.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from vilain_tamp.motion.core import Segment
from vilain_tamp.symbolic.plans import PlanStep, parse_plan_text

__all__ = ["SOLUTION_VERSION", "Solution", "solution_document", "read_solution", "sidecar_name", "load_solution"]

SOLUTION_VERSION = 1


@dataclass(frozen=True)
class Solution:
    """A verified plan and the segments that realise it (read from a document: no planning context)."""

    plan: list[PlanStep]
    segments: list[Segment]


def sidecar_name(record_path: str | Path) -> str:
    """The sidecar's file name for a record file: `trajectories.json` beside `episode.json`,
    `<stem>.trajectories.json` beside any other record (an eval's `episodes/<key>.json`)."""
    stem = Path(record_path).stem
    return "trajectories.json" if stem == "episode" else f"{stem}.trajectories.json"


def _matrix(T: np.ndarray) -> list[list[float]]:
    return [[round(float(v), 6) for v in row] for row in np.asarray(T, float)]


def _joints(q: Sequence[float] | np.ndarray) -> list[float]:
    return [round(float(v), 6) for v in q]


def solution_document(plan: Sequence[PlanStep], segments: Sequence[Segment], model: Any = None,
                      start_joints: dict[str, Sequence[float]] | None = None) -> dict[str, Any]:
    """The document of a verified solution. `model` (a `world.model.KitchenModel`) gives the skills'
    TCP poses and, without `start_joints`, the arms' home joints the plan starts from. A segment
    whose action does not follow the plan's order is a ValueError."""
    robots = list(model.robots) if model is not None else sorted({s.robot for s in segments if s.robot})
    joints: dict[str, list[float]] = {}
    for robot in robots:
        if start_joints is not None and robot in start_joints:
            joints[robot] = _joints(start_joints[robot])
        elif model is not None:
            joints[robot] = _joints(model.home(robot))
    actions: list[dict[str, Any]] = []
    position = -1
    for segment in segments:
        target = segment.step - 1 if segment.step is not None else -1
        if not max(position, 0) <= target < len(plan):
            raise ValueError(f"segment {'/'.join(segment.stage_path)} belongs to no plan action in order")
        while position < target:
            position += 1
            actions.append({"position": position + 1, "action": str(plan[position]),
                            "joints_before": {r: list(q) for r, q in joints.items()}, "stages": []})
        stage = segment.to_dict()
        if segment.kind == "skill" and segment.waypoints and segment.robot and model is not None:
            fk = model.kinematics(segment.robot).fk
            stage["start_tcp"] = _matrix(fk(segment.waypoints[0]))
            stage["end_tcp"] = _matrix(fk(segment.waypoints[-1]))
        actions[position]["stages"].append(stage)
        if segment.waypoints and segment.robot:
            joints[segment.robot] = _joints(segment.waypoints[-1])
    for index in range(len(actions), len(plan)):  # trailing actions without segments of their own
        actions.append({"position": index + 1, "action": str(plan[index]),
                        "joints_before": {r: list(q) for r, q in joints.items()}, "stages": []})
    return {"version": SOLUTION_VERSION, "plan": [str(step) for step in plan], "actions": actions}


def read_solution(data: Any, source: str = "trajectories") -> Solution:
    """Plan steps and segments of a document written by `solution_document`; ValueError says what is wrong."""
    if not isinstance(data, dict) or data.get("version") != SOLUTION_VERSION:
        raise ValueError(f"{source}: not a trajectories document of version {SOLUTION_VERSION}")
    plan_text = data.get("plan")
    actions = data.get("actions")
    if not isinstance(plan_text, list) or not all(isinstance(s, str) for s in plan_text) or not isinstance(actions, list):
        raise ValueError(f"{source}: needs a 'plan' (list of steps) and 'actions' (list)")
    plan = parse_plan_text("\n".join(plan_text)).steps
    if len(actions) != len(plan):
        raise ValueError(f"{source}: {len(actions)} actions for a plan of {len(plan)} steps")
    segments: list[Segment] = []
    for index, action in enumerate(actions):
        if not isinstance(action, dict) or not isinstance(action.get("stages"), list):
            raise ValueError(f"{source}: action {index + 1} needs a list of 'stages'")
        for stage in action["stages"]:
            try:
                segments.append(replace(Segment.from_dict(stage), step=index + 1))
            except ValueError as error:
                raise ValueError(f"{source}: action {index + 1}: {error}") from None
    return Solution(plan, segments)


def load_solution(record_path: str | Path, trajectories_file: str | None) -> Solution | None:
    """The solution a record names beside itself (None when it names none); ValueError if unreadable."""
    if not trajectories_file:
        return None
    path = Path(record_path).parent / trajectories_file
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as error:
        raise ValueError(f"{path}: cannot read the trajectories the record names ({error})") from None
    return read_solution(data, str(path))
