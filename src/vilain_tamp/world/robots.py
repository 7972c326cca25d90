"""What a UR5e arm with a parallel gripper is: DH chain, joint limits, link shapes, gripper, TCP.

Kinematics (kinematics.py), the MuJoCo model (model.py) and the collision checker all read the
robot from here, so the analytic chain and the simulated bodies cannot drift apart.

Sources: the UR5e DH parameters are Universal Robots' published values, as quoted in DESIGN.md
section 5 — d1 = 0.1625, a2 = -0.425, a3 = -0.3922, d4 = 0.1333, d5 = 0.0997, d6 = 0.0996,
alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). Everything else here (link radii, the side offsets of the
upper arm (~0.14 m) and forearm (~0.01 m) from the shoulder plane, the gripper's outer size and
its 85 mm stroke, the 0.15 m flange-to-TCP distance) is our own rounded approximation of a UR5e
with a Robotiq 2F-85-class gripper, good enough for collision proxies (capsules and boxes, not
meshes); it was not taken from a verified drawing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "UR5E_DH",
    "ARM_JOINT_NAMES",
    "ARM_LINK_NAMES",
    "GRIPPER_LINK_NAMES",
    "ARM_JOINT_LIMITS",
    "TCP_OFFSET",
    "GRIPPER_OPEN",
    "GRIPPER_CLOSED",
    "FINGER_THICKNESS",
    "FINGER_DEPTH",
    "FINGER_LENGTH",
    "FINGER_BASE_Z",
    "GRIPPER_BODY_SIZE",
    "LinkShape",
    "ARM_LINK_SHAPES",
    "HOME_CONFIGURATIONS",
    "DEFAULT_HOME",
    "tcp_offset",
    "link_name",
]


@dataclass(frozen=True)
class DH:
    """One row of a standard (distal) Denavit-Hartenberg table."""

    d: float
    a: float
    alpha: float


UR5E_DH: tuple[DH, ...] = (
    DH(0.1625, 0.0, math.pi / 2),
    DH(0.0, -0.425, 0.0),
    DH(0.0, -0.3922, 0.0),
    DH(0.1333, 0.0, math.pi / 2),
    DH(0.0997, 0.0, -math.pi / 2),
    DH(0.0996, 0.0, 0.0),
)

ARM_JOINT_NAMES: tuple[str, ...] = (
    "shoulder_pan_joint",
    "shoulder_lift_joint",
    "elbow_joint",
    "wrist_1_joint",
    "wrist_2_joint",
    "wrist_3_joint",
)

# Body i sits at DH frame i (base_link at frame 0), so MuJoCo's body poses are the DH frames.
ARM_LINK_NAMES: tuple[str, ...] = (
    "base_link",
    "shoulder_link",
    "upper_arm_link",
    "forearm_link",
    "wrist_1_link",
    "wrist_2_link",
    "wrist_3_link",
)

GRIPPER_LINK_NAMES: tuple[str, ...] = ("gripper_base_link", "left_inner_finger", "right_inner_finger")

# Chosen limits: +-2pi on every joint as on the real arm, except the elbow, which UR limits to +-pi
# in practice (the forearm would hit the upper arm beyond that).
ARM_JOINT_LIMITS: np.ndarray = np.array(
    [
        [-2 * math.pi, 2 * math.pi],
        [-2 * math.pi, 2 * math.pi],
        [-math.pi, math.pi],
        [-2 * math.pi, 2 * math.pi],
        [-2 * math.pi, 2 * math.pi],
        [-2 * math.pi, 2 * math.pi],
    ]
)
ARM_JOINT_LIMITS.setflags(write=False)

# Gripper (2F-85 class). In the flange frame (DH frame 6): +z points out of the flange (the
# approach direction), the fingers slide along +-y, x = y cross z.
GRIPPER_OPEN = 0.085  # m between the finger pads, fully open (2F-85 stroke)
GRIPPER_CLOSED = 0.0
GRIPPER_BODY_SIZE = (0.060, 0.130, 0.075)  # x (depth), y (across the fingers), z (along approach)
GRIPPER_COUPLING = (0.038, 0.015)  # radius, length of the flange coupling
FINGER_THICKNESS = 0.012  # along y (closing direction)
FINGER_DEPTH = 0.022  # along x
FINGER_LENGTH = 0.075  # along z
FINGER_BASE_Z = 0.090  # where the fingers start, from the flange
TCP_DEPTH = 0.150  # TCP: between the finger pads, 1.5 cm above the fingertips (tips at 0.165)


def tcp_offset() -> np.ndarray:
    """Flange -> TCP transform: a pure translation along the approach axis (z)."""
    T = np.eye(4)
    T[2, 3] = TCP_DEPTH
    return T


TCP_OFFSET = tcp_offset()
TCP_OFFSET.setflags(write=False)


@dataclass(frozen=True)
class LinkShape:
    """A collision/visual proxy of one arm link, given in the arm base frame at q = 0.

    kind "capsule"/"cylinder": `a`, `b` are the axis end points and `radius` the radius;
    kind "box": `a` is the centre, `b` the full extents (axis aligned in the base frame at q = 0).
    Giving shapes at q = 0 keeps them readable; model.py moves them into each body's own frame.
    """

    link: str
    kind: str
    a: tuple[float, float, float]
    b: tuple[float, float, float]
    radius: float = 0.0
    accent: bool = False  # drawn in the robot's accent colour (joint housings)


# At q = 0 the UR5e lies stretched along -x at shoulder height; joint axes 2-4 point along -y,
# the flange points along -y. Frame origins (base frame): 1 (0,0,.1625), 2 (-.425,0,.1625),
# 3 (-.8172,0,.1625), 4 (-.8172,-.1333,.1625), 5 (-.8172,-.1333,.0628), 6 (-.8172,-.2329,.0628).
_SH = 0.1625
_WX = -0.8172
ARM_LINK_SHAPES: tuple[LinkShape, ...] = (
    LinkShape("base_link", "cylinder", (0.0, 0.0, 0.0), (0.0, 0.0, 0.086), 0.076, True),
    # shoulder: vertical motor housing plus the shoulder-lift housing along joint 2's axis
    LinkShape("shoulder_link", "cylinder", (0.0, 0.0, 0.086), (0.0, 0.0, 0.20), 0.060),
    LinkShape("shoulder_link", "capsule", (0.0, 0.045, _SH), (0.0, -0.075, _SH), 0.060, True),
    # upper arm: tube offset ~0.138 m to the side of the shoulder plane, joint housings at both ends
    LinkShape("upper_arm_link", "capsule", (0.0, -0.138, _SH), (-0.425, -0.138, _SH), 0.054),
    LinkShape("upper_arm_link", "capsule", (-0.425, -0.16, _SH), (-0.425, -0.06, _SH), 0.050, True),
    # forearm: thinner tube, almost in the shoulder plane, from the elbow to the wrist
    LinkShape("forearm_link", "capsule", (-0.425, -0.03, _SH), (-0.425, 0.02, _SH), 0.045, True),
    LinkShape("forearm_link", "capsule", (-0.425, -0.007, _SH), (_WX, -0.007, _SH), 0.040),
    # wrist 1: housing on joint 4's axis, out to the wrist-2 axis
    LinkShape("wrist_1_link", "capsule", (_WX, -0.02, _SH), (_WX, -0.115, _SH), 0.040, True),
    # wrist 2: housing on joint 5's axis (vertical at q = 0), down to the wrist-3 axis
    LinkShape("wrist_2_link", "capsule", (_WX, -0.1333, _SH + 0.03), (_WX, -0.1333, 0.0628), 0.040),
    # wrist 3: housing on joint 6's axis, up to the flange
    LinkShape("wrist_3_link", "cylinder", (_WX, -0.1333, 0.0628), (_WX, -0.2329, 0.0628), 0.038, True),
)

# Ready pose ("home"): arm folded up behind the table edge, elbow up, gripper pointing straight
# down with the fingers closing along the line between the two bases. With the bases of
# DESIGN.md it puts a_bot's TCP at (0, -0.32, 1.17) and b_bot's at (0, 0.32, 1.17): 0.40 m above
# the table, clear of it and of the other arm. (IK of that pose, elbow-up branch, rounded.)
DEFAULT_HOME = np.array([2.4419, -2.3025, 1.7942, -1.0625, -math.pi / 2, -0.6997])
DEFAULT_HOME.setflags(write=False)
HOME_CONFIGURATIONS: dict[str, np.ndarray] = {"a_bot": DEFAULT_HOME, "b_bot": DEFAULT_HOME}


def link_name(robot: str, link: str) -> str:
    """Body name of a robot link, e.g. ``link_name("a_bot", "wrist_2_link") -> "a_bot_wrist_2_link"``."""
    return f"{robot}_{link}"
