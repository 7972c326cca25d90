"""The two UR5e arms in the MuJoCo model: one body per DH frame, joints, gripper, TCP marker.

Each arm link is a body placed exactly at its DH frame (see robots.py), so MuJoCo's body
poses equal `UR5eKinematics.link_frames`; the link pairs that always touch (neighbours, the
gripper's own parts) are excluded from contact here and allowed in the collision checker.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vilain_tamp.world import robots as rb
from vilain_tamp.world.kinematics import UR5eKinematics
from vilain_tamp.world.model.geoms import add_geom, rgba_list
from vilain_tamp.world.pose import inverse, quat_from_matrix
from vilain_tamp.world.scene.types import Robot

# Robot colours: light grey links with coloured joint caps, different per arm so an image tells
# the two apart; grippers dark.
_ROBOT_COLOURS = [
    ((0.78, 0.80, 0.84, 1.0), (0.16, 0.36, 0.72, 1.0)),  # a_bot: blue caps
    ((0.84, 0.82, 0.78, 1.0), (0.10, 0.56, 0.52, 1.0)),  # b_bot: teal caps
]
_GRIPPER_RGBA = (0.16, 0.16, 0.18, 1.0)
_PEDESTAL_RGBA = (0.30, 0.31, 0.34, 1.0)


def add_robot(spec: mujoco.MjSpec, robot_index: int, robot: Robot) -> None:
    """One arm with its pedestal and gripper; `robot_index` picks the colours that tell the arms apart."""
    name = robot.name
    link_rgba, cap_rgba = _ROBOT_COLOURS[robot_index % len(_ROBOT_COLOURS)]
    zero = UR5eKinematics().link_frames(np.zeros(6))  # DH frames at q = 0 in the base frame
    base_T = robot.base.matrix()
    parent = spec.worldbody
    bodies = []
    for i, link in enumerate(rb.ARM_LINK_NAMES):
        if i == 0:
            local = base_T
        else:
            local = inverse(zero[i - 1]) @ zero[i]
        body = parent.add_body(name=rb.link_name(name, link), pos=list(local[:3, 3]), quat=list(quat_from_matrix(local[:3, :3])))
        if i > 0:
            # joint i turns about z of DH frame i-1, through its origin; expressed in body i's frame
            to_child = inverse(local)
            body.add_joint(
                name=f"{name}_{rb.ARM_JOINT_NAMES[i - 1]}",
                type=mujoco.mjtJoint.mjJNT_HINGE,
                pos=list(to_child[:3, 3]),
                axis=list(to_child[:3, 2]),
                range=list(rb.ARM_JOINT_LIMITS[i - 1]),
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            )
        bodies.append(body)
        parent = body
    # link shapes are written at q = 0 in the base frame; move them into each body's frame
    for shape in rb.ARM_LINK_SHAPES:
        i = rb.ARM_LINK_NAMES.index(shape.link)
        to_body = inverse(zero[i])
        if shape.kind in ("capsule", "cylinder"):
            a = (to_body @ np.array([*shape.a, 1.0]))[:3]
            b = (to_body @ np.array([*shape.b, 1.0]))[:3]
            geom_type = mujoco.mjtGeom.mjGEOM_CAPSULE if shape.kind == "capsule" else mujoco.mjtGeom.mjGEOM_CYLINDER
            rgba = cap_rgba if shape.accent else link_rgba
            add_geom(bodies[i], type=geom_type, fromto=[*a, *b], size=[shape.radius, 0, 0], rgba=rgba_list(rgba))
    # pedestal under the base, down to the floor (part of the base link for collision purposes)
    height = float(base_T[2, 3])
    add_geom(bodies[0], type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0, 0, -height / 2], size=[0.075, 0.075, height / 2], rgba=rgba_list(_PEDESTAL_RGBA))
    # gripper on the flange (wrist_3 body = DH frame 6): +z approach, fingers slide along +-y
    gripper = bodies[-1].add_body(name=rb.link_name(name, "gripper_base_link"))
    coupling_r, coupling_len = rb.GRIPPER_COUPLING
    add_geom(gripper, type=mujoco.mjtGeom.mjGEOM_CYLINDER, fromto=[0, 0, 0, 0, 0, coupling_len], size=[coupling_r, 0, 0], rgba=rgba_list(_GRIPPER_RGBA))
    bx, by, bz = rb.GRIPPER_BODY_SIZE
    add_geom(
        gripper,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[0, 0, coupling_len + bz / 2],
        size=[bx / 2, by / 2, bz / 2],
        rgba=rgba_list(_GRIPPER_RGBA),
    )
    for side, sign in (("left", 1.0), ("right", -1.0)):
        finger = gripper.add_body(
            name=rb.link_name(name, f"{side}_inner_finger"),
            pos=[0, sign * rb.FINGER_THICKNESS / 2, rb.FINGER_BASE_Z + rb.FINGER_LENGTH / 2],
        )
        finger.add_joint(
            name=f"{name}_{side}_finger_joint",
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=[0, sign, 0],
            range=[0.0, rb.GRIPPER_OPEN / 2],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        )
        add_geom(
            finger,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[rb.FINGER_DEPTH / 2, rb.FINGER_THICKNESS / 2, rb.FINGER_LENGTH / 2],
            rgba=rgba_list((0.25, 0.25, 0.27, 1.0)),
        )
        # rubber pad on the inner face, visual only
        add_geom(
            finger,
            visual=True,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[0, -sign * (rb.FINGER_THICKNESS / 2 - 0.001), rb.TCP_DEPTH - (rb.FINGER_BASE_Z + rb.FINGER_LENGTH / 2)],
            size=[rb.FINGER_DEPTH / 2 - 0.002, 0.0012, 0.014],
            rgba=rgba_list((0.05, 0.05, 0.05, 1.0)),
        )
    gripper.add_body(name=f"{name}_tcp", pos=list(rb.TCP_OFFSET[:3, 3]))


def add_default_excludes(spec: mujoco.MjSpec, robot: str) -> None:
    """Pairs MuJoCo should never test: adjacent links and the gripper's own parts."""
    for a, b in _default_link_pairs(robot):
        spec.add_exclude(bodyname1=a, bodyname2=b)


def _default_link_pairs(robot: str) -> list[tuple[str, str]]:
    arm = [rb.link_name(robot, link) for link in rb.ARM_LINK_NAMES]
    base, left, right = (rb.link_name(robot, link) for link in rb.GRIPPER_LINK_NAMES)
    pairs = list(zip(arm[:-1], arm[1:]))
    pairs += [
        (arm[4], arm[6]),  # wrist 1 - wrist 3: same compact wrist assembly
        (arm[6], base),
        (base, left),
        (base, right),
        (left, right),
    ]
    return pairs


def default_allowed_link_pairs(robot: str) -> list[tuple[str, str]]:
    """Link pairs of one robot that may always touch (adjacent links, gripper parts)."""
    return _default_link_pairs(robot)
