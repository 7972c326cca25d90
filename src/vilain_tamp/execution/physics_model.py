"""The physics model for execution: the planning scene's kitchen, made to move under its own dynamics.

It is composed from the same Scene with the same builders as `world.model.build_model` (so every
body, geom and name is the one the planner checked against) and then given what physics needs:

- both UR5e arms under joint position control: one position actuator per joint with the gains
  below, torques capped at the UR5e's rated joint torques, gravity compensated on every arm and
  gripper body (as the UR controller does), a reflected rotor inertia (armature) per joint;
- parallel grippers whose two fingers are actuated (force-limited position servos);
- foods, tools and slices as free bodies with mass (density per material) and friction;
  locations, fixtures and the table are static (bodies without joints);
- per robot and movable object one weld constraint, inactive: the grasp *assist*, which the
  simulator may switch on only while both fingers touch the object (simulator.py records it);
- elliptic friction cones with a high impratio, the MuJoCo-recommended setting for grasping.

Parked objects (slices before slicing, a food after it) float under gravity compensation
far below the floor, as in the planning model.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from vilain_tamp.world import robots as rb
from vilain_tamp.world.materials import DENSITY, FRICTION, TIMESTEP, make_physical
from vilain_tamp.world.model.geoms import lighter
from vilain_tamp.world.model.items import slices_shape, slices_size
from vilain_tamp.world.model.kitchen import KitchenModel, MovableObject, compose_spec
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import read_only
from vilain_tamp.world.scene.types import Scene

__all__ = ["ArmGains", "PhysicsModel", "build_physics_model", "ARM_GAINS", "FINGER_KP", "FINGER_FORCE", "FRICTION",
           "CUT_BIT", "DENSITY"]

# Rated joint torques of the UR5e (N m): 150 for base, shoulder and elbow, 28 for the wrists; the
# `max_effort` values of ros-industrial/universal_robot ur_description/config/ur5e/joint_limits.yaml,
# which cites Universal Robots' "Max. joint torques" support article and the UR5e User Manual 5.8.
UR5E_MAX_TORQUE = (150.0, 150.0, 150.0, 28.0, 28.0, 28.0)


@dataclass(frozen=True)
class ArmGains:
    """Joint position servo: force = kp (q_ref - q) - kv qdot; armature is the reflected rotor inertia."""

    kp: float  # N m / rad
    kv: float  # N m s / rad
    armature: float  # kg m^2


# Our choice (not a UR number): stiff enough that tracking errors stay below a milliradian or two
# at the UR5e's speed limit, critically damped or more for the link inertias, stable at dt = 2 ms.
ARM_GAINS = (
    ArmGains(6000.0, 250.0, 0.2),  # shoulder pan
    ArmGains(6000.0, 250.0, 0.2),  # shoulder lift
    ArmGains(4000.0, 160.0, 0.15),  # elbow
    ArmGains(800.0, 30.0, 0.05),  # wrist 1
    ArmGains(800.0, 30.0, 0.05),  # wrist 2
    ArmGains(800.0, 30.0, 0.05),  # wrist 3
)
FINGER_KP = 1500.0  # N/m per finger
FINGER_KV = 15.0  # N s/m
#: force limit per finger (N): a Robotiq 2F-85 grips with 20 to 235 N; we stay at the gentle end
FINGER_FORCE = 30.0
CUT_BIT = 2  # contype/conaffinity bit of a knife while it cuts (it then meets only the workspace)


@dataclass
class PhysicsModel:
    """The compiled physics model plus the lookups execution needs (names as in the planning model)."""

    kitchen: KitchenModel  # the physics mj wrapped like the planning model (rendering, labels, qpos slices)
    arm_actuators: dict[str, np.ndarray]  # robot -> 6 actuator ids
    finger_actuators: dict[str, np.ndarray]  # robot -> 2 actuator ids
    welds: dict[tuple[str, str], int]  # (robot, object) -> equality id
    finger_geoms: dict[str, tuple[np.ndarray, np.ndarray]]  # robot -> (left geoms, right geoms)
    object_geoms: dict[str, np.ndarray]  # movable object -> its collision geoms

    @property
    def mj(self) -> mujoco.MjModel:
        return self.kitchen.mj

    @staticmethod
    def velocity_feedforward() -> np.ndarray:
        """kv/kp per joint: ctrl = q_ref + (kv/kp) qdot_ref turns the servo into PD on the velocity error."""
        return np.array([g.kv / g.kp for g in ARM_GAINS])


def _make_physical(spec: mujoco.MjSpec, scene: Scene) -> None:
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    for robot in scene.robots:
        for link in rb.ARM_LINK_NAMES + rb.GRIPPER_LINK_NAMES:
            spec.body(rb.link_name(robot.name, link)).gravcomp = 1.0
        for j, joint_name in enumerate(rb.ARM_JOINT_NAMES):
            joint = spec.joint(f"{robot.name}_{joint_name}")
            joint.armature = ARM_GAINS[j].armature
            act = spec.add_actuator(name=f"{robot.name}_{joint_name}_servo", target=joint.name,
                                    trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_position(kp=ARM_GAINS[j].kp, kv=ARM_GAINS[j].kv)
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-UR5E_MAX_TORQUE[j], UR5E_MAX_TORQUE[j]]
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
        for side in ("left", "right"):
            joint = spec.joint(f"{robot.name}_{side}_finger_joint")
            joint.armature = 0.002
            act = spec.add_actuator(name=f"{robot.name}_{side}_finger_servo", target=joint.name,
                                    trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_position(kp=FINGER_KP, kv=FINGER_KV)
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-FINGER_FORCE, FINGER_FORCE]
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
            for geom in spec.body(rb.link_name(robot.name, f"{side}_inner_finger")).geoms:
                if geom.contype:
                    geom.friction = list(FRICTION)
                    geom.condim = 4
                    geom.priority = 1  # the pads' friction governs a grasp
    for item in scene.items:
        names = [item.name] + ([slices_name(item.name)] if item.kind == "food" else [])
        for name in names:
            kind = "slices" if name != item.name else item.kind
            make_physical(spec.body(name), kind)
    for robot in scene.robots:
        gripper = rb.link_name(robot.name, "gripper_base_link")
        for item in scene.items:
            names = [item.name] + ([slices_name(item.name)] if item.kind == "food" else [])
            for name in names:
                spec.add_equality(name=f"assist_{robot.name}_{name}", type=mujoco.mjtEq.mjEQ_WELD,
                                  objtype=mujoco.mjtObj.mjOBJ_BODY, name1=gripper, name2=name, active=False)


def build_physics_model(scene: Scene) -> PhysicsModel:
    """Compile the physics model of `scene` (see the module docstring)."""
    spec, parked = compose_spec(scene)
    spec.modelname = scene.name.replace(".", "_") + "_physics"
    _make_physical(spec, scene)
    mj = spec.compile()
    objects: dict[str, MovableObject] = {}
    for item in scene.items:
        body_id = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, item.name)
        objects[item.name] = MovableObject(item.name, item.kind, item.shape, item.size, item.rgba, None, body_id,
                                           int(mj.jnt_qposadr[mj.body_jntadr[body_id]]), read_only(parked[item.name]))
    for item in scene.items:
        if item.kind != "food":
            continue
        name = slices_name(item.name)
        body_id = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, name)
        objects[name] = MovableObject(name, "slices", slices_shape(item), slices_size(item),
                                      lighter(item.rgba, 0.45), item.name, body_id,
                                      int(mj.jnt_qposadr[mj.body_jntadr[body_id]]), read_only(parked[name]))
    kitchen = KitchenModel(scene, mj, objects)
    arm, fingers, finger_geoms = {}, {}, {}
    for robot in scene.robot_names:
        arm[robot] = np.array([mj.actuator(f"{robot}_{j}_servo").id for j in rb.ARM_JOINT_NAMES])
        fingers[robot] = np.array([mj.actuator(f"{robot}_{s}_finger_servo").id for s in ("left", "right")])
        left, right = (np.array(kitchen.geoms_of(rb.link_name(robot, f"{s}_inner_finger"))) for s in ("left", "right"))
        finger_geoms[robot] = (left, right)
    welds = {}
    for i in range(mj.neq):
        name = mj.equality(i).name
        if name.startswith("assist_"):
            robot = next(r for r in scene.robot_names if name.startswith(f"assist_{r}_"))
            welds[(robot, name[len(f"assist_{robot}_"):])] = i
    geoms = {name: np.array(kitchen.geoms_of(name)) for name in objects}
    return PhysicsModel(kitchen, arm, fingers, welds, finger_geoms, geoms)
