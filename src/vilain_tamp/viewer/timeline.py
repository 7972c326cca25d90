"""The stored trajectories as frames: every body's world pose along the plan, action by action.

The viewer does not plan or simulate anything: it replays the verified solution's segments from
the scene's start state the way the dense replay does (scene events first, then the moving arm's
waypoints), interpolating between waypoints so that no joint moves more than `STEP_RAD` between
two frames, and asks MuJoCo's forward kinematics (`mj_kinematics`, through the world layer's
`StateWriter`) where each drawn body is. Held objects follow the gripper because the state holds
their grasp. All frames are computed once, so scrubbing is a lookup.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Sequence

import mujoco
import numpy as np

from vilain_tamp.motion.core import Segment
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.world.events import apply_events
from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.state import WorldState

__all__ = ["ActionSpan", "Poses", "StageSpan", "STEP_RAD", "Timeline", "build_timeline", "poses_of"]

#: the largest joint change between two frames (rad): smooth at 30 frames a second
STEP_RAD = 0.03


@dataclass(frozen=True)
class Poses:
    """World poses of the drawn bodies in one moment: positions (B x 3) and quaternions wxyz (B x 4)."""

    positions: np.ndarray
    quats: np.ndarray


def poses_of(model: KitchenModel, writer: StateWriter, data: mujoco.MjData, state: WorldState,
             bodies: np.ndarray) -> Poses:
    """Where MuJoCo's kinematics puts `bodies` in `state`."""
    writer.write(state, data)
    return Poses(np.array(data.xpos[bodies], dtype=np.float32), np.array(data.xquat[bodies], dtype=np.float32))


@dataclass(frozen=True)
class StageSpan:
    """One stage of the solution: its path, kind, arm, comment and the frames it covers."""

    action: int  # index into Timeline.actions
    path: str
    kind: str
    robot: str | None
    comment: str
    first: int
    last: int

    @property
    def name(self) -> str:
        return self.path.split("/")[-1]


@dataclass(frozen=True)
class ActionSpan:
    """One plan action and the frames from its first to its last stage."""

    position: int  # from 1
    text: str
    first: int
    last: int


@dataclass
class Timeline:
    """Frames of the solution: body poses per frame, and which stage each frame belongs to."""

    bodies: np.ndarray  # body ids drawn, in the order of every pose array
    positions: np.ndarray  # F x B x 3
    quats: np.ndarray  # F x B x 4 (wxyz)
    frame_stage: np.ndarray  # F: index into stages, -1 for the start frame
    actions: list[ActionSpan] = field(default_factory=list)
    stages: list[StageSpan] = field(default_factory=list)
    #: the world state when each action starts (for failure snapshots of later attempts)
    action_states: list[WorldState] = field(default_factory=list)

    @property
    def frames(self) -> int:
        return int(self.positions.shape[0])

    def poses(self, frame: int) -> Poses:
        return Poses(self.positions[frame], self.quats[frame])

    def stage_at(self, frame: int) -> StageSpan | None:
        index = int(self.frame_stage[frame])
        return self.stages[index] if index >= 0 else None

    def action_at(self, frame: int) -> int | None:
        stage = self.stage_at(frame)
        return stage.action if stage is not None else None


def _interpolated(start: np.ndarray, waypoints: Sequence[np.ndarray]) -> list[np.ndarray]:
    """The joint vectors along `waypoints` from `start`, no joint moving more than STEP_RAD a frame."""
    out: list[np.ndarray] = []
    previous = np.asarray(start, float)
    for waypoint in waypoints:
        q = np.asarray(waypoint, float)
        span = float(np.max(np.abs(q - previous)))
        if span < 1e-9:
            continue
        count = max(1, math.ceil(span / STEP_RAD))
        out += [previous + (q - previous) * (k / count) for k in range(1, count + 1)]
        previous = q
    return out


def build_timeline(model: KitchenModel, start: WorldState, plan: Sequence[PlanStep], segments: Sequence[Segment],
                   bodies: np.ndarray) -> Timeline:
    """Frames of `segments` (a verified solution of `plan`) replayed from `start`.

    A segment whose events do not fit the replayed state is a ValueError naming its stage (the
    trajectories file is input: it may have been edited by hand or come from another scene)."""
    writer, data = StateWriter(model), mujoco.MjData(model.mj)
    frames: list[Poses] = [poses_of(model, writer, data, start, bodies)]
    frame_stage = [-1]
    actions: list[ActionSpan] = []
    stages: list[StageSpan] = []
    action_states: list[WorldState] = []
    state = start
    for segment in segments:
        in_plan = segment.step is not None and 0 < segment.step <= len(plan)
        index = segment.step - 1 if in_plan else max(len(actions) - 1, 0)
        while len(actions) <= index and len(actions) < len(plan):  # an action without stages starts and ends here
            action_states.append(state)
            actions.append(ActionSpan(len(actions) + 1, str(plan[len(actions)]), len(frames), len(frames)))
        first = len(frames)
        if segment.robot is not None and segment.robot not in model.robots:
            raise ValueError(f"stage {'/'.join(segment.stage_path)}: no robot {segment.robot!r} in the scene "
                             f"(robots: {', '.join(model.robots)})")
        try:
            state = apply_events(state, segment.events) if segment.events else state
        except (KeyError, ValueError) as error:
            raise ValueError(f"stage {'/'.join(segment.stage_path)}: its scene events do not fit: {error}") from None
        if segment.waypoints and segment.robot:
            for q in _interpolated(state.joint_values(segment.robot), segment.waypoints):
                state = state.with_joints(segment.robot, q)
                frames.append(poses_of(model, writer, data, state, bodies))
        if len(frames) == first:  # a scene change, or a motion that stays put: one frame still shows it
            frames.append(poses_of(model, writer, data, state, bodies))
        stages.append(StageSpan(index, "/".join(segment.stage_path), segment.kind, segment.robot, segment.comment,
                                first, len(frames) - 1))
        frame_stage += [len(stages) - 1] * (len(frames) - first)
        if index < len(actions):
            actions[index] = replace(actions[index], last=len(frames) - 1)
    while len(actions) < len(plan):
        action_states.append(state)
        actions.append(ActionSpan(len(actions) + 1, str(plan[len(actions)]), len(frames) - 1, len(frames) - 1))
    return Timeline(bodies, np.stack([f.positions for f in frames]), np.stack([f.quats for f in frames]),
                    np.array(frame_stage, dtype=np.int64), actions, stages, action_states)
