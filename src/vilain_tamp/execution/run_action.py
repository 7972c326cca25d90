"""Run one action's programme in the simulation: track motions, command grippers, run the skill.

Motions are timed with the UR5e limits (timing.py) and tracked. A gripper stage closes or opens
the fingers and then handles the grasp events the planner recorded: a grasp (`attach`) or a
fixture hold (`hold`) engages the weld assist only if both fingers touch the object, and says so
in a `GraspRecord`; a seeded slip makes the pads slippery and withholds the assist. The slicing
skill is a black box: the knife is driven from the skill's start pose to its end pose (cutting:
it meets only the workspace); if the end pose is not reached the action halts with a failure;
on success the food is replaced by its slices where the food physically lay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.execution.disturb import SLIP_FRICTION, DisturbanceEvent, horizontal
from vilain_tamp.execution.effects import ExecutionFailure
from vilain_tamp.execution.records import GraspRecord, StageRecord
from vilain_tamp.execution.simulator import Simulator
from vilain_tamp.execution.timing import UR5E_LIMITS, JointLimits, time_path
from vilain_tamp.execution.trajectory import ActionProgram, ExecStage
from vilain_tamp.motion.skills import known_skill
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.world.pose import rot_z

__all__ = ["ActionRun", "ActionRunner", "SKILL_SPEED", "SKILL_POSITION_TOLERANCE", "SKILL_ANGLE_TOLERANCE"]

SKILL_SPEED = 0.2  # the skill runs at this fraction of the arm's limits (a slow, force-limited cut)
SKILL_POSITION_TOLERANCE = 0.01  # m: how close the TCP must come to the skill's end pose
SKILL_ANGLE_TOLERANCE = 0.1  # rad


def _cutting(step: PlanStep) -> tuple[str, str] | None:
    """The (tool, surface) a skill cuts with and on, as its SkillSpec declares (`cuts`, `cut_on`)."""
    spec = known_skill(step.action)
    if spec is None or spec.cuts is None or spec.cut_on is None or len(step.args) <= max(spec.cuts[0], spec.cut_on):
        return None
    return step.args[spec.cuts[0]], step.args[spec.cut_on]


@dataclass
class ActionRun:
    """What running one action produced."""

    stages: list[StageRecord] = field(default_factory=list)
    grasps: list[GraspRecord] = field(default_factory=list)
    disturbances: list[DisturbanceEvent] = field(default_factory=list)
    failure: ExecutionFailure | None = None


class ActionRunner:
    """Runs programmes on one simulator; `rng` draws the seeded disturbances."""

    def __init__(self, sim: Simulator, rng: np.random.Generator, grasp_slip: float = 0.0,
                 slice_shift: float = 0.0, limits: JointLimits = UR5E_LIMITS) -> None:
        self.sim, self.rng = sim, rng
        self.grasp_slip, self.slice_shift = grasp_slip, slice_shift
        self.limits = limits
        self.slipping: set[str] = set()  # robots whose pads are slippery until they open

    def run(self, program: ActionProgram) -> ActionRun:
        out = ActionRun()
        step = program.step
        cutting = None
        try:
            for stage in program.stages:
                began = self.sim.time
                record = StageRecord(program.position, str(step), stage.name, stage.kind, stage.robot, began, 0.0)
                if stage.kind == "move":
                    self._move(stage, record, self.limits)
                elif stage.kind == "skill":
                    cutting = _cutting(step)
                    if cutting:
                        self.sim.cutting(cutting[0], cutting[1], True)
                    self._move(stage, record, self.limits.scaled(SKILL_SPEED))
                    out.failure = self._skill_end(program, stage)
                elif stage.kind == "gripper":
                    self._gripper(program, stage, record, out)
                else:
                    self._events(program, stage, out)
                record.duration = self.sim.time - began
                out.stages.append(record)
                if out.failure is not None:
                    break
        finally:
            if cutting:
                self.sim.cutting(cutting[0], cutting[1], False)
        return out

    # ------------------------------------------------------------------ stages
    def _move(self, stage: ExecStage, record: StageRecord, limits: JointLimits) -> None:
        robot = stage.arm
        q_now = self.sim.joints(robot)
        record.start_jump_rad = round(float(np.max(np.abs(q_now - stage.path[0]))), 6)
        timed = time_path([q_now, *stage.path], limits)
        record.tracking_error_rad = round(self.sim.follow(robot, timed), 6)

    def _skill_end(self, program: ActionProgram, stage: ExecStage) -> ExecutionFailure | None:
        tcp = self.sim.tcp_pose(stage.arm)
        goal = stage.end_tcp
        if goal is None:  # `_stage` gives every skill its end pose
            raise ValueError(f"skill stage {stage.name} has no end pose")
        distance = float(np.linalg.norm(tcp[:3, 3] - goal[:3, 3]))
        cos = (np.trace(goal[:3, :3].T @ tcp[:3, :3]) - 1.0) / 2.0
        angle = float(math.acos(min(1.0, max(-1.0, cos))))
        if distance <= SKILL_POSITION_TOLERANCE and angle <= SKILL_ANGLE_TOLERANCE:
            return None
        return ExecutionFailure(str(program.step), program.position, "the skill's end pose reached",
                                f"the TCP stopped {100 * distance:.1f} cm and {math.degrees(angle):.0f} deg from it",
                                reason=FailureKind.SKILL_END_NOT_REACHED,
                                details={"distance_m": round(distance, 5), "angle_rad": round(angle, 4)})

    def _gripper(self, program: ActionProgram, stage: ExecStage, record: StageRecord, out: ActionRun) -> None:
        if stage.opening is not None:
            robot = stage.arm
            opening_before = self.sim.gripper_opening(robot)
            if stage.opening > 2 * self.sim.finger_ref[robot] and robot in self.slipping:
                self.sim.finger_friction(robot, None)
                self.slipping.discard(robot)
            reached = self.sim.command_gripper(robot, stage.opening)
            record.note = f"opening {1000 * opening_before:.1f} -> {1000 * reached:.1f} mm (planned {1000 * stage.opening:.1f})"
        for event in stage.events:
            if event.kind in ("attach", "hold") and event.robot is not None:
                out.grasps.append(self._grasp(program, event.name, event.robot, event.kind, out))
            elif event.kind in ("detach", "release"):
                self.sim.release_assist(event.name)

    def _grasp(self, program: ActionProgram, name: str, robot: str, kind: str, out: ActionRun) -> GraspRecord:
        left, right = self.sim.finger_contacts(robot, name) if name in self.sim.present() else (False, False)
        slip = kind == "attach" and self.grasp_slip > 0 and float(self.rng.uniform()) < self.grasp_slip
        if slip:
            self.sim.finger_friction(robot, SLIP_FRICTION)
            self.slipping.add(robot)
            out.disturbances.append(DisturbanceEvent("grasp_slip", name, self.sim.time,
                                                     {"robot": robot, "pad_friction": SLIP_FRICTION}))
            assist = False
        else:
            assist = self.sim.engage_assist(robot, name) if name in self.sim.present() else False
        return GraspRecord(program.position, robot, name, kind, left, right, assist, slip, round(self.sim.time, 4))

    def _events(self, program: ActionProgram, stage: ExecStage, out: ActionRun) -> None:
        vanished = [e.name for e in stage.events if e.kind == "vanish"]
        for event in stage.events:
            if event.kind == "release":
                self.sim.release_assist(event.name)
            elif event.kind == "vanish":
                continue  # handled with the appearance it makes room for
            elif event.kind == "appear":
                source = self.sim.kitchen.objects[event.name].source
                if source is not None and source in vanished and source in self.sim.present():
                    self._into_slices(source, event.name, out)
                elif event.pose is not None:
                    self.sim.place(event.name, np.array(event.pose, float).reshape(4, 4))
            elif event.kind == "detach":
                self.sim.release_assist(event.name)
        for name in vanished:
            if name in self.sim.present():
                self.sim.park(name)

    def _into_slices(self, food: str, slices: str, out: ActionRun) -> None:
        """The food becomes its slices where it physically lies (yaw of its long axis, on its support)."""
        pose = self.sim.object_pose(food)
        thickness = self.sim.kitchen.objects[slices].size[2]
        bottom = pose[2, 3] - self._half_height(food)
        T = np.eye(4)
        T[:3, :3] = rot_z(math.atan2(pose[1, 0], pose[0, 0]))[:3, :3]
        T[:3, 3] = (pose[0, 3], pose[1, 3], bottom + thickness / 2 + 0.001)
        self.sim.park(food)
        if self.slice_shift > 0:
            shift = horizontal(self.rng, self.slice_shift)
            T[:3, 3] += shift
            out.disturbances.append(DisturbanceEvent("slice_shift", slices, self.sim.time,
                                                     {"offset_m": [round(float(v), 4) for v in shift[:2]]}))
        self.sim.place(slices, T)
        self.sim.run_for(0.3)

    def _half_height(self, name: str) -> float:
        item = self.sim.kitchen.scene.item(name)
        low, high = item.z_range()
        return float(item.pose.xyz[2] - low)
