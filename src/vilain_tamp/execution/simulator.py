"""The running simulation: servo references, gripper commands, the grasp assist, object bookkeeping.

One `Simulator` owns an MjData of the physics model and steps it at the model's timestep. Arms
follow timed joint paths through their position servos, with velocity feed-forward
(ctrl = q_ref + (kv/kp) qdot_ref, so the servo acts as PD on the tracking error); an arm that is
not moving holds its last reference. Grippers close by driving the fingers a little past the
object (force-limited), so a grasp holds by contact and friction.

The grasp assist is a weld between a gripper and an object that may engage only while both
fingers touch that object (`engage_assist` refuses otherwise); every engagement is reported to
the caller, which records it. Opening a gripper releases the assist of everything it held.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping

import mujoco
import numpy as np

from vilain_tamp.execution.physics_model import CUT_BIT, FRICTION, PhysicsModel
from vilain_tamp.execution.timing import TimedPath
from vilain_tamp.world.robots import GRIPPER_OPEN

__all__ = ["Simulator", "GRIPPER_SPEED", "SQUEEZE"]

GRIPPER_SPEED = 0.15  # m/s of opening change: the Robotiq 2F-85's top closing speed (150 mm/s)
SQUEEZE = 0.02  # m: how far past the planned grip width the fingers are driven when closing


def _pose(xpos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = np.asarray(xmat).reshape(3, 3)
    T[:3, 3] = xpos
    return T


class Simulator:
    """A physics simulation of one kitchen, stepped by the executor."""

    def __init__(self, physics: PhysicsModel) -> None:
        self.physics = physics
        self.kitchen = physics.kitchen
        self.m = physics.mj
        self.d = mujoco.MjData(self.m)
        self.dt = float(self.m.opt.timestep)
        self.robots = self.kitchen.robots
        self._ff = physics.velocity_feedforward()
        self.q_ref = {r: np.array(self.kitchen.home(r), float) for r in self.robots}
        self.qd_ref = {r: np.zeros(6) for r in self.robots}
        self.finger_ref = {r: GRIPPER_OPEN / 2 for r in self.robots}
        self.assist: dict[str, str] = {}  # object -> robot whose weld holds it
        self.parked: set[str] = set()
        self._tcp = {r: self.kitchen.body_id(self.kitchen.tcp_body(r)) for r in self.robots}
        self._arm = {r: self.kitchen.arm_qpos(r) for r in self.robots}
        self._fingers = {r: self.kitchen.finger_qpos(r) for r in self.robots}
        self._finger_dof = {r: np.array([self.m.jnt_dofadr[self.m.actuator_trnid[a, 0]]
                                         for a in physics.finger_actuators[r]]) for r in self.robots}
        self._cut_saved: dict[int, tuple[int, int]] = {}
        self._pad_friction = FRICTION[0]  # as built: the shared model may still carry an earlier run's slip
        self.frame_hook: Callable[["Simulator"], None] | None = None
        self.frame_period = math.inf
        self._next_frame = 0.0
        self.steps = 0

    # ------------------------------------------------------------------ state
    @property
    def time(self) -> float:
        return float(self.d.time)

    def reset(self, poses: Mapping[str, np.ndarray]) -> None:
        """Arms at home, grippers open, every object in `poses` there, every other one parked; the
        pads as built. The MjModel is the executor's, shared by its runs: what a run changes in it
        (a slip's pad friction, the gravity compensation of parked objects) is set afresh here, so
        that a run does not depend on the runs before it."""
        mujoco.mj_resetData(self.m, self.d)
        for r in self.robots:
            self.finger_friction(r, None)
        for r in self.robots:
            self.d.qpos[self._arm[r]] = self.q_ref[r]
            self.d.qpos[self._fingers[r]] = self.finger_ref[r]
        self.parked.clear()
        for name in self.kitchen.objects:
            if name in poses:
                self.place(name, poses[name])
            else:
                self.park(name)
        mujoco.mj_forward(self.m, self.d)

    def joints(self, robot: str) -> np.ndarray:
        return np.array(self.d.qpos[self._arm[robot]])

    def gripper_opening(self, robot: str) -> float:
        return float(np.sum(self.d.qpos[self._fingers[robot]]))

    def tcp_pose(self, robot: str) -> np.ndarray:
        body = self._tcp[robot]
        return _pose(self.d.xpos[body], self.d.xmat[body])

    def object_pose(self, name: str) -> np.ndarray:
        body = self.kitchen.objects[name].body_id
        return _pose(self.d.xpos[body], self.d.xmat[body])

    def object_speed(self, name: str) -> float:
        adr = self.m.jnt_dofadr[self.m.body_jntadr[self.kitchen.objects[name].body_id]]
        return float(np.linalg.norm(self.d.qvel[adr:adr + 3]))

    def present(self) -> set[str]:
        return set(self.kitchen.objects) - self.parked

    # ------------------------------------------------------------------ objects
    def _free_adr(self, name: str) -> tuple[int, int]:
        body = self.kitchen.objects[name].body_id
        joint = self.m.body_jntadr[body]
        return int(self.m.jnt_qposadr[joint]), int(self.m.jnt_dofadr[joint])

    def place(self, name: str, pose: np.ndarray) -> None:
        """Put an object at a world pose, at rest, under gravity (a teleport: disturbances, slices)."""
        qadr, vadr = self._free_adr(name)
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.asarray(pose, float)[:3, :3].reshape(-1))
        self.d.qpos[qadr:qadr + 3] = np.asarray(pose, float)[:3, 3]
        self.d.qpos[qadr + 3:qadr + 7] = quat
        self.d.qvel[vadr:vadr + 6] = 0.0
        self.m.body_gravcomp[self.kitchen.objects[name].body_id] = 0.0
        self.parked.discard(name)

    def park(self, name: str) -> None:
        """Take an object out of the world (far below the floor, floating)."""
        self.release_assist(name)
        self.place(name, self.kitchen.objects[name].parked)
        self.m.body_gravcomp[self.kitchen.objects[name].body_id] = 1.0
        self.parked.add(name)

    # ------------------------------------------------------------------ contacts and the assist
    def finger_contacts(self, robot: str, name: str) -> tuple[bool, bool]:
        """(left, right): does each finger of `robot` touch object `name` now?"""
        ncon = self.d.ncon
        if ncon == 0:
            return False, False
        g1 = np.asarray(self.d.contact.geom1[:ncon])
        g2 = np.asarray(self.d.contact.geom2[:ncon])
        obj = self.physics.object_geoms[name]
        out = []
        for finger in self.physics.finger_geoms[robot]:
            hit = (np.isin(g1, finger) & np.isin(g2, obj)) | (np.isin(g2, finger) & np.isin(g1, obj))
            out.append(bool(np.any(hit)))
        return out[0], out[1]

    def touching(self, name: str) -> set[int]:
        """Geom ids in contact with object `name`."""
        ncon = self.d.ncon
        g1 = np.asarray(self.d.contact.geom1[:ncon])
        g2 = np.asarray(self.d.contact.geom2[:ncon])
        obj = self.physics.object_geoms[name]
        return set(g2[np.isin(g1, obj)].tolist()) | set(g1[np.isin(g2, obj)].tolist())

    def engage_assist(self, robot: str, name: str) -> bool:
        """Weld `name` to `robot`'s gripper where it is now, only if both fingers touch it."""
        if not all(self.finger_contacts(robot, name)):
            return False
        eq = self.physics.welds[(robot, name)]
        b1, b2 = self.m.eq_obj1id[eq], self.m.eq_obj2id[eq]
        rel_pos = np.zeros(3)
        rel_quat = np.zeros(4)
        inv_pos, inv_quat = np.zeros(3), np.zeros(4)
        mujoco.mju_negPose(inv_pos, inv_quat, self.d.xpos[b1], self.d.xquat[b1])
        mujoco.mju_mulPose(rel_pos, rel_quat, inv_pos, inv_quat, self.d.xpos[b2], self.d.xquat[b2])
        data = self.m.eq_data[eq]
        data[0:3] = 0.0
        data[3:6] = rel_pos
        data[6:10] = rel_quat
        data[10] = 1.0
        self.d.eq_active[eq] = 1
        self.assist[name] = robot
        return True

    def release_assist(self, name: str) -> None:
        robot = self.assist.pop(name, None)
        if robot is not None:
            self.d.eq_active[self.physics.welds[(robot, name)]] = 0

    def release_all(self, robot: str) -> list[str]:
        names = [n for n, r in self.assist.items() if r == robot]
        for name in names:
            self.release_assist(name)
        return names

    def finger_friction(self, robot: str, sliding: float | None) -> None:
        """Set the sliding friction of `robot`'s finger pads (None: back to the model's)."""
        for geoms in self.physics.finger_geoms[robot]:
            for g in geoms:
                value = self._pad_friction if sliding is None else sliding
                self.m.geom_friction[g, 0] = value

    def cutting(self, tool: str, workspace: str, on: bool) -> None:
        """While a knife cuts it meets only the workspace: food it passes through is cut, not pushed."""
        if on and not self._cut_saved:
            for g in self.physics.object_geoms[tool]:
                self._cut_saved[int(g)] = (int(self.m.geom_contype[g]), int(self.m.geom_conaffinity[g]))
                self.m.geom_contype[g] = CUT_BIT
                self.m.geom_conaffinity[g] = CUT_BIT
            for g in self.kitchen.geoms_of(workspace):
                self._cut_saved[int(g)] = (int(self.m.geom_contype[g]), int(self.m.geom_conaffinity[g]))
                self.m.geom_contype[g] |= CUT_BIT
                self.m.geom_conaffinity[g] |= CUT_BIT
        elif not on:
            for g, (contype, conaffinity) in self._cut_saved.items():
                self.m.geom_contype[g] = contype
                self.m.geom_conaffinity[g] = conaffinity
            self._cut_saved.clear()

    # ------------------------------------------------------------------ stepping
    def step(self, n: int = 1) -> None:
        d = self.d
        for _ in range(n):
            for r in self.robots:
                acts = self.physics.arm_actuators[r]
                d.ctrl[acts] = self.q_ref[r] + self._ff * self.qd_ref[r]
                d.ctrl[self.physics.finger_actuators[r]] = self.finger_ref[r]
            mujoco.mj_step(self.m, d)
            self.steps += 1
            if d.time >= self._next_frame and self.frame_hook is not None:
                self._next_frame = d.time + self.frame_period
                self.frame_hook(self)

    def run_for(self, seconds: float) -> None:
        self.step(max(1, int(round(seconds / self.dt))))

    def follow(self, robot: str, timed: TimedPath, settle_s: float = 0.1) -> float:
        """Track a timed joint path; the largest joint tracking error (rad) seen on the way."""
        steps = int(math.ceil(timed.duration / self.dt))
        arm = self._arm[robot]
        worst = 0.0
        for k in range(1, steps + 1):
            q, qd = timed.sample(k * self.dt)
            self.q_ref[robot], self.qd_ref[robot] = q, qd
            self.step()
            worst = max(worst, float(np.max(np.abs(self.d.qpos[arm] - q))))
        self.q_ref[robot], self.qd_ref[robot] = np.array(timed.last), np.zeros(6)
        self.run_for(settle_s)
        return worst

    def command_gripper(self, robot: str, opening: float, timeout_s: float = 1.2) -> float:
        """Open to `opening`, or close towards it (driven SQUEEZE past it, force-limited), at the
        gripper's speed; returns once the fingers have stopped. Opening releases the assist."""
        current = 2 * self.finger_ref[robot]
        closing = opening < current - 1e-6
        if not closing:
            self.release_all(robot)
        goal = max(0.0, opening - SQUEEZE) if closing else min(GRIPPER_OPEN, opening)
        rate = GRIPPER_SPEED * self.dt
        began = self.time
        still = 0.0
        dof = self._finger_dof[robot]
        while self.time - began < timeout_s:
            if abs(2 * self.finger_ref[robot] - goal) > 1e-9:
                nxt = 2 * self.finger_ref[robot] + np.clip(goal - 2 * self.finger_ref[robot], -rate, rate)
                self.finger_ref[robot] = float(nxt) / 2
            self.step()
            moving = float(np.max(np.abs(self.d.qvel[dof])))
            still = still + self.dt if moving < 2e-3 else 0.0
            if still > 0.06 and abs(2 * self.finger_ref[robot] - goal) < 1e-9:
                break  # at the goal, or stopped against an object with the full squeeze applied
        return self.gripper_opening(robot)
