"""Write a WorldState into a MuJoCo MjData: the one place that maps state values to qpos.

Collision checking and rendering both need body and geom poses for a state; doing it in one
function keeps them in agreement. Only `mj_kinematics` runs (twice when an object is held: the
second pass places held objects at TCP x grasp offset), which is all collision needs.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vilain_tamp.world.model import KitchenModel
from vilain_tamp.world.pose import to_xyz_quat
from vilain_tamp.world.state import Attachment, WorldState

__all__ = ["StateWriter"]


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
