"""Build the MuJoCo model of a scene with MjSpec, and name everything the other modules look up.

One compiled model serves kinematics checks, collision queries, rendering and (later) physics.
Everything that can move at run time is already in it, so no edit needs a recompilation:
- each arm link is a body placed exactly at its DH frame (see robots.py), so MuJoCo's body
  poses equal `UR5eKinematics.link_frames`;
- each item, and a `<food>_slices` body per food, is a free-joint body; an absent object
  (slices before slicing, a removed item) is parked far below the floor, each in its own spot;
- grasping does not re-parent bodies: an attached object's free joint is set every time from
  the TCP pose and the grasp offset (see state.py and mjsync.py).
A genuinely new object (not in the scene) needs `build_model(scene.with_item(item))`.

The builders live with their idea: `robots` (the arms), `locations` (fixtures and
locations), `items` (items and slices), `scenery` (floor, lights, camera),
`geoms` (shapes and colours), `names` (names of added bodies). This module
assembles them and owns the name <-> id lookups; it re-exports their public names.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from vilain_tamp.world import robots as rb
from vilain_tamp.world.kinematics import UR5eKinematics
from vilain_tamp.world.model.geoms import lighter
from vilain_tamp.world.model.items import (
    SLICE_COUNT,
    SLICE_PITCH,
    SLICE_THICKNESS,
    add_item,
    add_slices,
    slices_shape,
    slices_size,
)
from vilain_tamp.world.model.locations import HOLDER_FLOOR, HOLDER_SLOT, add_fixture, add_location
from vilain_tamp.world.model.names import slices_name, wall_name
from vilain_tamp.world.model.robots import add_default_excludes, add_robot, default_allowed_link_pairs
from vilain_tamp.world.model.scenery import CAMERA_EYE, CAMERA_FOVY, CAMERA_NAME, CAMERA_TARGET, add_camera, add_decor
from vilain_tamp.world.pose import from_xyz_yaw, read_only
from vilain_tamp.world.scene.types import Scene

__all__ = [
    "KitchenModel",
    "MovableObject",
    "build_model",
    "slices_name",
    "slices_size",
    "slices_shape",
    "default_allowed_link_pairs",
    "CAMERA_NAME",
    "CAMERA_EYE",
    "CAMERA_TARGET",
    "CAMERA_FOVY",
    "SLICE_COUNT",
    "SLICE_PITCH",
    "SLICE_THICKNESS",
    "HOLDER_SLOT",
    "HOLDER_FLOOR",
    "wall_name",
]

_PARK_Z = -5.0  # absent objects wait here, below the (visual only) floor, out of every view


@dataclass(frozen=True)
class MovableObject:
    """A free-joint body: an item of the scene or the slices of a food."""

    name: str
    kind: str  # "food", "tool" or "slices"
    shape: str  # shape of the main (graspable) geometry
    size: tuple[float, float, float]  # full extents of the main geometry in the object frame
    rgba: tuple[float, float, float, float]
    source: str | None  # the food the slices come from
    body_id: int
    qpos_adr: int
    parked: np.ndarray  # pose while absent


class KitchenModel:
    """A compiled MuJoCo model of one scene plus every name <-> id lookup the world layer needs."""

    def __init__(self, scene: Scene, mj: mujoco.MjModel, objects: dict[str, MovableObject]) -> None:
        self.scene = scene
        self.mj = mj
        self.robots: tuple[str, ...] = scene.robot_names
        self.objects: dict[str, MovableObject] = objects
        self._body_ids = {mj.body(i).name: i for i in range(mj.nbody)}
        self.body_names: tuple[str, ...] = tuple(mj.body(i).name for i in range(mj.nbody))
        self.geom_body: np.ndarray = np.array(mj.geom_bodyid, dtype=np.int64)
        self._kinematics: dict[str, UR5eKinematics] = {}
        self._home: dict[str, np.ndarray] = {}
        self._arm_adr: dict[str, slice] = {}
        self._finger_adr: dict[str, slice] = {}
        for robot in scene.robots:
            self._kinematics[robot.name] = UR5eKinematics(robot.base.matrix(), rb.TCP_OFFSET)
            home = np.array(robot.home if robot.home is not None else rb.HOME_CONFIGURATIONS.get(robot.name, rb.DEFAULT_HOME), dtype=float)
            home.setflags(write=False)
            self._home[robot.name] = home
            first = int(mj.joint(f"{robot.name}_{rb.ARM_JOINT_NAMES[0]}").qposadr[0])
            self._arm_adr[robot.name] = slice(first, first + 6)
            left = int(mj.joint(f"{robot.name}_left_finger_joint").qposadr[0])
            right = int(mj.joint(f"{robot.name}_right_finger_joint").qposadr[0])
            if right != left + 1:
                raise RuntimeError("finger joints are expected to be consecutive in qpos")
            self._finger_adr[robot.name] = slice(left, left + 2)
        #: walls and rims: body name -> the location they belong to
        self.part_of: dict[str, str] = {
            wall_name(loc.name): loc.name for loc in scene.locations if wall_name(loc.name) in self._body_ids
        }
        # segmentation labels: one per robot, fixture, location and movable object
        labels = list(self.robots) + [f.name for f in scene.fixtures] + [loc.name for loc in scene.locations]
        labels += list(objects)
        self.labels: tuple[str, ...] = tuple(labels)
        label_index = {name: i for i, name in enumerate(labels)}
        self.body_label = np.full(mj.nbody, -1, dtype=np.int32)
        for body_id, name in enumerate(self.body_names):
            owner = self.owner(name)
            if owner in label_index:
                self.body_label[body_id] = label_index[owner]

    # ------------------------------------------------------------------ robots
    def kinematics(self, robot: str) -> UR5eKinematics:
        """Closed-form FK/IK of `robot` in world coordinates."""
        return self._kinematics[self._robot(robot)]

    def home(self, robot: str) -> np.ndarray:
        """Ready configuration of `robot`: arm up, gripper pointing down, clear of the table and the other arm."""
        return self._home[self._robot(robot)]

    def arm_links(self, robot: str) -> tuple[str, ...]:
        """Body names of the arm links, base first."""
        self._robot(robot)
        return tuple(rb.link_name(robot, link) for link in rb.ARM_LINK_NAMES)

    def gripper_links(self, robot: str) -> tuple[str, ...]:
        """Body names of the gripper (base, then the two fingers)."""
        self._robot(robot)
        return tuple(rb.link_name(robot, link) for link in rb.GRIPPER_LINK_NAMES)

    def finger_links(self, robot: str) -> tuple[str, ...]:
        """Body names of the two fingers."""
        return self.gripper_links(robot)[1:]

    def links(self, robot: str) -> tuple[str, ...]:
        """Every body of the robot (arm links then gripper links), excluding the TCP marker."""
        return self.arm_links(robot) + self.gripper_links(robot)

    def tcp_body(self, robot: str) -> str:
        """Name of the massless body marking the TCP (useful to compare FK with MuJoCo)."""
        return f"{self._robot(robot)}_tcp"

    def arm_qpos(self, robot: str) -> slice:
        """Where the six arm joints sit in qpos."""
        return self._arm_adr[self._robot(robot)]

    def finger_qpos(self, robot: str) -> slice:
        """Where the two finger slides sit in qpos (each = half the opening)."""
        return self._finger_adr[self._robot(robot)]

    def _robot(self, robot: str) -> str:
        if robot not in self._kinematics:
            raise KeyError(f"no robot {robot!r} (robots: {', '.join(self.robots)})")
        return robot

    # ------------------------------------------------------------------ names
    def body_id(self, name: str) -> int:
        """MuJoCo body id of a named body (KeyError if absent)."""
        try:
            return self._body_ids[name]
        except KeyError:
            raise KeyError(f"no body {name!r} in model {self.scene.name!r}") from None

    def body_name(self, body_id: int) -> str:
        """Name of a body id."""
        return self.body_names[body_id]

    def has_body(self, name: str) -> bool:
        return name in self._body_ids

    def owner(self, body: str) -> str:
        """The robot a link belongs to, the location a wall belongs to, or the body itself."""
        if body in self.part_of:
            return self.part_of[body]
        for robot in self.robots:
            if body.startswith(robot + "_") and body in self._body_ids and body not in self.objects:
                return robot
        return body

    def item_of(self, name: str) -> str:
        """The scene's item a movable body shows: the food, for its slices; any other name itself."""
        found = self.objects.get(name)
        return found.source if found is not None and found.source else name

    def expand(self, name: str) -> tuple[str, ...]:
        """Body names meant by `name`: all links for a robot name, the gripper for '<robot>_gripper'."""
        if name in self._kinematics:
            return self.links(name)
        for robot in self.robots:
            if name == f"{robot}_gripper":
                return self.gripper_links(robot)
        self.body_id(name)
        return (name,)

    def geoms_of(self, body: str) -> tuple[int, ...]:
        """Ids of the collision geoms of a body."""
        body_id = self.body_id(body)
        return tuple(
            int(g)
            for g in np.flatnonzero(self.geom_body == body_id)
            if self.mj.geom_contype[g] or self.mj.geom_conaffinity[g]
        )

    def support_names(self) -> tuple[str, ...]:
        """Names things can stand on: locations and fixtures."""
        return tuple(loc.name for loc in self.scene.locations) + tuple(f.name for f in self.scene.fixtures)


def build_model(scene: Scene) -> KitchenModel:
    """Compile the MuJoCo model of `scene` (robots, table, locations, items, their slices, camera)."""
    spec, parked = compose_spec(scene)
    mj = spec.compile()
    objects: dict[str, MovableObject] = {}
    for item in scene.items:
        body_id = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, item.name)
        objects[item.name] = MovableObject(
            item.name, item.kind, item.shape, item.size, item.rgba, None, body_id, int(mj.jnt_qposadr[mj.body_jntadr[body_id]]), read_only(parked[item.name])
        )
    for item in scene.items:
        if item.kind != "food":
            continue
        name = slices_name(item.name)
        body_id = mujoco.mj_name2id(mj, mujoco.mjtObj.mjOBJ_BODY, name)
        objects[name] = MovableObject(
            name, "slices", slices_shape(item), slices_size(item), lighter(item.rgba, 0.45), item.name, body_id,
            int(mj.jnt_qposadr[mj.body_jntadr[body_id]]), read_only(parked[name]),
        )
    return KitchenModel(scene, mj, objects)


def compose_spec(scene: Scene) -> tuple[mujoco.MjSpec, dict[str, np.ndarray]]:
    """The kitchen of `scene` as an uncompiled MjSpec, with where each absent object is parked:
    the planning model compiles it as it is, the execution model (execution/physics_model.py)
    adds actuators and physics first."""
    spec = mujoco.MjSpec()
    spec.modelname = scene.name.replace(".", "_")
    spec.compiler.degree = False
    spec.compiler.fusestatic = False
    spec.compiler.alignfree = False
    spec.compiler.autolimits = True
    spec.option.timestep = 0.002
    spec.visual.global_.offwidth = 1920
    spec.visual.global_.offheight = 1080
    spec.visual.map.znear = 0.01
    spec.visual.map.zfar = 50.0
    spec.stat.extent = 2.0
    spec.stat.center = [0.0, 0.0, 0.9]
    add_decor(spec)
    for i, robot in enumerate(scene.robots):
        add_robot(spec, i, robot)
    for fixture in scene.fixtures:
        add_fixture(spec, fixture)
    for loc in scene.locations:
        add_location(spec, loc)
    parked: dict[str, np.ndarray] = {}
    for item in scene.items:
        add_item(spec, item)
    k = 0
    for item in scene.items:
        if item.kind == "food":
            name = slices_name(item.name)
            parked[name] = from_xyz_yaw((3.0 * k - 6.0, 20.0, _PARK_Z), 0.0)
            add_slices(spec, item, parked[name])
            k += 1
    for item in scene.items:
        parked[item.name] = from_xyz_yaw((3.0 * k - 6.0, 20.0, _PARK_Z), 0.0)
        k += 1
    add_camera(spec)
    for robot in scene.robots:
        add_default_excludes(spec, robot.name)
    return spec, parked
