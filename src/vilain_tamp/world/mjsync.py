"""Write a WorldState into a MuJoCo MjData: the one place that maps state values to qpos.

Collision checking and rendering both need body and geom poses for a state; doing it in one
function keeps them in agreement. Only `mj_kinematics` runs (twice when an object is held: the
second pass places held objects at TCP x grasp offset), which is all collision needs.

`write_arm` is the fast path of a motion search: when an MjData already holds a state, a new
configuration of one arm changes only that arm's joints and what it carries, so only those qpos
entries are written. MuJoCo's kinematics is a pure function of qpos, so the result is identical
to writing the whole state `state.with_joints(robot, q)`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.pose import to_xyz_quat
from vilain_tamp.world.state import Attachment, WorldState

__all__ = ["ArmMotion", "StateWriter"]


class ArmMotion:
    """What `write_arm` needs to move one arm of a written state: its qpos slice and its load.

    `carried` holds (qpos address, position, quaternion in the TCP frame) of each object the arm
    holds in `state`; computed once per (state, arm), so a query does no dictionary walking.
    """

    __slots__ = ("state", "robot", "arm", "tcp", "carried")

    def __init__(self, state: WorldState, robot: str, arm: slice, tcp: int,
                 carried: tuple[tuple[int, np.ndarray, np.ndarray], ...]) -> None:
        self.state, self.robot, self.arm, self.tcp, self.carried = state, robot, arm, tcp, carried


class StateWriter:
    """Writes states of one model into an MjData (owns no data; keeps small caches)."""

    def __init__(self, model: KitchenModel) -> None:
        self.model = model
        self._arms = [(model.arm_qpos(r), model.finger_qpos(r), r) for r in model.robots]
        self._tcp_ids = {r: model.body_id(model.tcp_body(r)) for r in model.robots}
        self._pos = np.zeros(3)
        self._quat = np.zeros(4)
        self._grasps: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def write(self, state: WorldState, data: mujoco.MjData) -> mujoco.MjData:
        """Set qpos from `state` and compute the kinematics; returns `data`."""
        if state.model is not self.model:
            raise ValueError("state belongs to another KitchenModel")
        m = self.model.mj
        data.qpos[:] = state.objects_qpos()
        for arm, fingers, robot in self._arms:
            data.qpos[arm] = state.joints[robot]
            half = state.grippers[robot] / 2.0
            data.qpos[fingers] = (half, half)
        mujoco.mj_kinematics(m, data)
        if state.attachments:
            for name, attachment in state.attachments.items():
                adr = self.model.objects[name].qpos_adr
                rel_pos, rel_quat = self._grasp(attachment)
                tcp = self._tcp_ids[attachment.robot]
                mujoco.mju_mulPose(self._pos, self._quat, data.xpos[tcp], data.xquat[tcp], rel_pos, rel_quat)
                data.qpos[adr : adr + 3] = self._pos
                data.qpos[adr + 3 : adr + 7] = self._quat
            mujoco.mj_kinematics(m, data)
        return data

    def arm_motion(self, state: WorldState, robot: str) -> ArmMotion:
        """The plan of `write_arm` for moving `robot` in `state` (KeyError for an unknown robot)."""
        if state.model is not self.model:
            raise ValueError("state belongs to another KitchenModel")
        if robot not in state.joints:
            raise KeyError(f"no robot {robot!r}")
        arm = next(a for a, _, r in self._arms if r == robot)
        carried = []
        for name, attachment in state.attachments.items():
            if attachment.robot == robot:
                rel_pos, rel_quat = self._grasp(attachment)
                carried.append((self.model.objects[name].qpos_adr, rel_pos, rel_quat))
        return ArmMotion(state, robot, arm, self._tcp_ids[robot], tuple(carried))

    def write_arm(self, motion: ArmMotion, q: np.ndarray, data: mujoco.MjData) -> mujoco.MjData:
        """Move one arm of the state `data` holds (written by `write`, or by `write_arm` of the same
        motion) to `q`, with what it carries, and compute the kinematics: the same data as
        `write(motion.state.with_joints(motion.robot, q), data)`. The caller tracks what `data` holds."""
        m = self.model.mj
        data.qpos[motion.arm] = q
        mujoco.mj_kinematics(m, data)
        if motion.carried:
            tcp = motion.tcp
            pos, quat = self._pos, self._quat
            for adr, rel_pos, rel_quat in motion.carried:
                mujoco.mju_mulPose(pos, quat, data.xpos[tcp], data.xquat[tcp], rel_pos, rel_quat)
                data.qpos[adr : adr + 3] = pos
                data.qpos[adr + 3 : adr + 7] = quat
            mujoco.mj_kinematics(m, data)
        return data

    def _grasp(self, attachment: Attachment) -> tuple[np.ndarray, np.ndarray]:
        key = id(attachment.tcp_T_object)
        cached = self._grasps.get(key)
        if cached is None or cached[2] is not attachment.tcp_T_object:
            pos, quat = to_xyz_quat(attachment.tcp_T_object)
            if len(self._grasps) > 256:
                self._grasps.clear()
            cached = (pos, quat, attachment.tcp_T_object)
            self._grasps[key] = cached
        return cached[0], cached[1]
