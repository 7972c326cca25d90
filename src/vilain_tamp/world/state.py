"""The geometric state of the kitchen as an immutable value.

The motion planner keeps one state per interface state of its task graph and branches from it
freely, so a state never changes: every edit (`with_joints`, `attach`, ...) returns a copy that
shares everything it did not change. Arrays inside are read-only.

What a state holds: joint values and gripper opening per robot; the world pose of every present,
free (not held) object and what it stands on; for held objects the robot and the object's pose in
that robot's TCP frame (so the object follows the arm); which free objects an arm holds down
(fixtures) on their workspace; which optional objects are present (slices appear after slicing);
and extra allowed-collision pairs.

A state is written into a record as a `contract.WorldSnapshot` (`snapshot()`) and read back with
the kitchen model (`from_snapshot`), exactly: the same joints, poses, attachments and collisions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Mapping

import numpy as np

from vilain_tamp.contract.world_snapshot import HeldObject, Matrix, WorldSnapshot
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.pose import Floats, inverse, to_xyz_quat
from vilain_tamp.world.robots import GRIPPER_CLOSED, GRIPPER_OPEN
from vilain_tamp.world.scene.types import Scene

__all__ = ["Attachment", "WorldState", "initial_state", "KEEP"]


class _Keep:
    def __repr__(self) -> str:
        return "KEEP"


KEEP: Any = _Keep()  # "leave the support as it is" marker for `with_object_pose`


def _checked_array(array: Any, shape: tuple[int, ...], what: str) -> np.ndarray:
    out = np.array(array, dtype=float)
    if out.shape != shape:
        raise ValueError(f"{what}: expected shape {shape}, got {out.shape}")
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{what}: expected finite numbers")
    out.setflags(write=False)
    return out


def _rows(pose: np.ndarray) -> Matrix:
    return tuple((float(r[0]), float(r[1]), float(r[2]), float(r[3])) for r in pose)


@dataclass(frozen=True)
class Attachment:
    """An object held by a robot: its pose in the robot's TCP frame."""

    robot: str
    tcp_T_object: np.ndarray


@dataclass(frozen=True, eq=False)
class WorldState:
    """Joint values, gripper openings, object poses, attachments, presence, extra allowed pairs."""

    model: KitchenModel = field(repr=False)
    joints: Mapping[str, np.ndarray]
    grippers: Mapping[str, float]
    poses: Mapping[str, np.ndarray]
    supports: Mapping[str, str]
    attachments: Mapping[str, Attachment]
    present: frozenset[str]
    allowed: frozenset[frozenset[str]] = frozenset()
    #: free objects held down on their support by an arm (the fixture of a slicing task): name -> robot
    fixtured: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    # derived data shared between copies that did not change it (qpos of free objects, ACM mask)
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    # ------------------------------------------------------------------ reading
    def joint_values(self, robot: str) -> np.ndarray:
        """The six joint angles of `robot` (read-only array)."""
        return self.joints[robot]

    def gripper_opening(self, robot: str) -> float:
        """Distance between the finger pads of `robot`'s gripper, in metres."""
        return self.grippers[robot]

    def tcp_pose(self, robot: str) -> np.ndarray:
        """World pose of `robot`'s TCP (z approach, y closing axis)."""
        return self.model.kinematics(robot).fk(self.joints[robot])

    def is_present(self, name: str) -> bool:
        """True if the object exists in the world now (slices only after slicing)."""
        return name in self.present

    def attached_to(self, name: str) -> str | None:
        """The robot holding `name`, or None."""
        attachment = self.attachments.get(name)
        return attachment.robot if attachment else None

    def held_by(self, robot: str) -> tuple[str, ...]:
        """Objects `robot` holds, sorted by name."""
        return tuple(sorted(n for n, a in self.attachments.items() if a.robot == robot))

    def fixtured_by(self, name: str) -> str | None:
        """The robot holding the free object `name` down on its support, or None."""
        return self.fixtured.get(name)

    def hand_busy(self, robot: str) -> tuple[str, ...]:
        """What occupies `robot`'s gripper: the objects it holds and those it fixtures, sorted."""
        fixtures = tuple(n for n, r in self.fixtured.items() if r == robot)
        return tuple(sorted(self.held_by(robot) + fixtures))

    def support_of(self, name: str) -> str | None:
        """What a free object stands on (None while held or if unknown)."""
        return self.supports.get(name)

    def object_pose(self, name: str) -> np.ndarray:
        """World pose of a present object, following the arm if it is held."""
        attachment = self.attachments.get(name)
        if attachment is not None:
            return self.tcp_pose(attachment.robot) @ attachment.tcp_T_object
        try:
            return self.poses[name]
        except KeyError:
            if name in self.model.objects:
                raise KeyError(f"object {name!r} is not present") from None
            raise KeyError(f"no movable object {name!r}") from None

    def objects_on(self, support: str) -> tuple[str, ...]:
        """Free objects standing on a location or fixture, sorted."""
        return tuple(sorted(n for n, s in self.supports.items() if s == support))

    # ------------------------------------------------------------------ editing
    def _evolve(self, keep_objects: bool, keep_allowed: bool, **changes: Any) -> "WorldState":
        new = object.__new__(WorldState)
        new.__dict__.update(self.__dict__)
        new.__dict__.update(changes)
        cache: dict = {}
        if keep_objects and "objects_qpos" in self._cache:
            cache["objects_qpos"] = self._cache["objects_qpos"]
        if keep_allowed and "allowed_mask" in self._cache:
            cache["allowed_mask"] = self._cache["allowed_mask"]
        new.__dict__["_cache"] = cache
        return new

    def with_joints(self, robot: str, q: Floats) -> "WorldState":
        """Copy with `robot`'s six joint angles set to `q`."""
        if robot not in self.joints:
            raise KeyError(f"no robot {robot!r}")
        joints = dict(self.joints)
        joints[robot] = _checked_array(q, (6,), f"joint values of {robot}")
        return self._evolve(True, True, joints=MappingProxyType(joints))

    def with_gripper(self, robot: str, opening: float) -> "WorldState":
        """Copy with `robot`'s gripper opened to `opening` metres (0 = closed, 0.085 = open)."""
        if robot not in self.grippers:
            raise KeyError(f"no robot {robot!r}")
        value = float(opening)
        if not (GRIPPER_CLOSED - 1e-9 <= value <= GRIPPER_OPEN + 1e-9) or math.isnan(value):
            raise ValueError(f"gripper opening of {robot}: expected {GRIPPER_CLOSED}..{GRIPPER_OPEN} m, got {opening}")
        grippers = dict(self.grippers)
        grippers[robot] = min(max(value, GRIPPER_CLOSED), GRIPPER_OPEN)
        return self._evolve(True, True, grippers=MappingProxyType(grippers))

    def with_object_pose(self, name: str, pose: np.ndarray, on: str | None = KEEP) -> "WorldState":
        """Copy with a free, present object moved to world `pose`; `on` sets what it stands on."""
        self._require_present(name)
        if name in self.attachments:
            raise ValueError(f"{name!r} is held by {self.attachments[name].robot}; detach it first")
        poses = dict(self.poses)
        poses[name] = _checked_array(pose, (4, 4), f"pose of {name}")
        supports = self._supports_with(name, on)
        return self._evolve(False, on is KEEP, poses=MappingProxyType(poses), supports=supports)

    def attach(self, name: str, robot: str) -> "WorldState":
        """Copy where `robot` holds `name`, keeping the object's current pose relative to the TCP."""
        self._require_present(name)
        if robot not in self.joints:
            raise KeyError(f"no robot {robot!r}")
        if name in self.attachments:
            raise ValueError(f"{name!r} is already held by {self.attachments[name].robot}")
        if name in self.fixtured and self.fixtured[name] != robot:
            raise ValueError(f"{name!r} is fixtured by {self.fixtured[name]}")
        relative = inverse(self.tcp_pose(robot)) @ self.poses[name]
        attachments = dict(self.attachments)
        attachments[name] = Attachment(robot, _checked_array(relative, (4, 4), f"grasp of {name}"))
        poses = dict(self.poses)
        del poses[name]
        supports = dict(self.supports)
        supports.pop(name, None)
        return self._evolve(
            False, False, poses=MappingProxyType(poses), supports=MappingProxyType(supports), attachments=MappingProxyType(attachments)
        )

    def detach(self, name: str, on: str | None = None) -> "WorldState":
        """Copy where the held object `name` is released where it is now; `on` is what it now stands on."""
        if name not in self.attachments:
            raise ValueError(f"{name!r} is not held")
        pose = self.object_pose(name)
        attachments = dict(self.attachments)
        del attachments[name]
        poses = dict(self.poses)
        poses[name] = _checked_array(pose, (4, 4), f"pose of {name}")
        supports = self._supports_with(name, on)
        return self._evolve(
            False, False, poses=MappingProxyType(poses), supports=supports, attachments=MappingProxyType(attachments)
        )

    def add_object(self, name: str, pose: np.ndarray, on: str | None = None) -> "WorldState":
        """Copy where a pre-allocated absent object (e.g. `cucumber_slices`) appears at `pose`."""
        if name not in self.model.objects:
            raise KeyError(f"no movable object {name!r} in the model (new objects need build_model)")
        if name in self.present:
            raise ValueError(f"{name!r} is already present")
        poses = dict(self.poses)
        poses[name] = _checked_array(pose, (4, 4), f"pose of {name}")
        supports = self._supports_with(name, on)
        return self._evolve(
            False, False, poses=MappingProxyType(poses), supports=supports, present=self.present | {name}
        )

    def remove_object(self, name: str) -> "WorldState":
        """Copy without the object `name` (it is parked out of the world; also released if held,
        let go if fixtured, and its extra allowed contacts dropped)."""
        self._require_present(name)
        poses = dict(self.poses)
        poses.pop(name, None)
        supports = dict(self.supports)
        supports.pop(name, None)
        attachments = dict(self.attachments)
        attachments.pop(name, None)
        fixtured = {k: v for k, v in self.fixtured.items() if k != name}
        return self._evolve(
            False,
            False,
            poses=MappingProxyType(poses),
            supports=MappingProxyType(supports),
            attachments=MappingProxyType(attachments),
            present=self.present - {name},
            fixtured=MappingProxyType(fixtured),
            allowed=frozenset(pair for pair in self.allowed if name not in pair),  # contacts go with it
        )

    def hold_down(self, name: str, robot: str) -> "WorldState":
        """Copy where `robot` fixtures the free object `name` (it stays where it stands)."""
        self._require_present(name)
        if robot not in self.joints:
            raise KeyError(f"no robot {robot!r}")
        if name in self.attachments:
            raise ValueError(f"{name!r} is held by {self.attachments[name].robot}; it cannot be fixtured")
        if name in self.fixtured:
            raise ValueError(f"{name!r} is already fixtured by {self.fixtured[name]}")
        return self._evolve(True, True, fixtured=MappingProxyType({**self.fixtured, name: robot}))

    def release_hold(self, name: str) -> "WorldState":
        """Copy where the fixture hold on `name` is let go (no-op if there is none)."""
        if name not in self.fixtured:
            return self
        fixtured = dict(self.fixtured)
        del fixtured[name]
        return self._evolve(True, True, fixtured=MappingProxyType(fixtured))

    def with_allowed(self, a: str, b: str) -> "WorldState":
        """Copy where bodies `a` and `b` may touch (robot names mean all their links)."""
        for name in (a, b):
            self.model.expand(name)
        return self._evolve(True, False, allowed=self.allowed | {frozenset((a, b))})

    def without_allowed(self, a: str, b: str) -> "WorldState":
        """Copy where an extra allowed pair added with `with_allowed` is removed again."""
        return self._evolve(True, False, allowed=self.allowed - {frozenset((a, b))})

    def _require_present(self, name: str) -> None:
        if name not in self.model.objects:
            raise KeyError(f"no movable object {name!r}")
        if name not in self.present:
            raise KeyError(f"object {name!r} is not present")

    def _supports_with(self, name: str, on: Any) -> Mapping[str, str]:
        if on is KEEP:
            return self.supports
        supports = dict(self.supports)
        if on is None:
            supports.pop(name, None)
        else:
            if on not in self.model.support_names() and on not in self.model.objects:
                raise KeyError(f"{on!r} is not a location, fixture or object to stand on")
            supports[name] = on
        return MappingProxyType(supports)

    # ------------------------------------------------------------------ record boundary
    def snapshot(self) -> WorldSnapshot:
        """This state as plain data, for a record (`from_snapshot` reads it back with the model)."""
        return WorldSnapshot(
            joints={robot: tuple(float(v) for v in q) for robot, q in self.joints.items()},
            grippers={robot: float(v) for robot, v in self.grippers.items()},
            poses={name: _rows(pose) for name, pose in self.poses.items()},
            supports=dict(self.supports),
            attachments={name: HeldObject(a.robot, _rows(a.tcp_T_object)) for name, a in self.attachments.items()},
            present=tuple(sorted(self.present)),
            allowed=tuple(sorted(tuple(sorted(pair)) for pair in self.allowed)),
            fixtured=dict(self.fixtured),
        )

    @staticmethod
    def from_snapshot(snapshot: WorldSnapshot, model: KitchenModel, where: str = "moment") -> "WorldState":
        """The state a snapshot of `model`'s kitchen holds; a snapshot of another kitchen (an arm,
        an object or a support the model does not have, an object both free and held) is a
        ValueError naming `where`."""
        robots = set(model.robots)
        for what, names in (("joints", snapshot.joints), ("grippers", snapshot.grippers)):
            if set(names) != robots:
                raise ValueError(f"{where}.{what}: expected the arms {sorted(robots)}, got {sorted(names)}")
        free, held, present = set(snapshot.poses), set(snapshot.attachments), set(snapshot.present)
        unknown = sorted((free | held | present | set(snapshot.fixtured)) - set(model.objects))
        if unknown:
            raise ValueError(f"{where}: {unknown[0]!r} is not a movable object of this kitchen")
        if free & held or free | held != present:
            raise ValueError(f"{where}: expected every present object either posed or held, once "
                             f"(posed {sorted(free)}, held {sorted(held)}, present {sorted(present)})")
        for name, on in snapshot.supports.items():
            if name not in free or (on not in model.support_names() and on not in model.objects):
                raise ValueError(f"{where}.supports.{name}: expected a free object on a location, fixture or object, "
                                 f"got {name!r} on {on!r}")
        for name, robot in [(n, a.robot) for n, a in snapshot.attachments.items()] + list(snapshot.fixtured.items()):
            if robot not in robots:
                raise ValueError(f"{where}: {name!r} is held by {robot!r}, which is not an arm of this kitchen")
        for name in {name for pair in snapshot.allowed for name in pair}:
            try:
                model.expand(name)
            except KeyError:
                raise ValueError(f"{where}.allowed: {name!r} is not a body, arm or gripper of this kitchen") from None
        grippers = {}
        for robot, opening in snapshot.grippers.items():
            if not GRIPPER_CLOSED - 1e-9 <= opening <= GRIPPER_OPEN + 1e-9:
                raise ValueError(f"{where}.grippers.{robot}: expected {GRIPPER_CLOSED}..{GRIPPER_OPEN} m, got {opening}")
            grippers[robot] = opening
        return WorldState(
            model=model,
            joints=MappingProxyType({r: _checked_array(q, (6,), f"{where}.joints.{r}") for r, q in snapshot.joints.items()}),
            grippers=MappingProxyType(grippers),
            poses=MappingProxyType({n: _checked_array(p, (4, 4), f"{where}.poses.{n}") for n, p in snapshot.poses.items()}),
            supports=MappingProxyType(dict(snapshot.supports)),
            attachments=MappingProxyType({n: Attachment(a.robot, _checked_array(a.tcp_T_object, (4, 4),
                                                                                f"{where}.attachments.{n}"))
                                          for n, a in snapshot.attachments.items()}),
            present=frozenset(present),
            allowed=frozenset(frozenset(pair) for pair in snapshot.allowed),
            fixtured=MappingProxyType(dict(snapshot.fixtured)),
        )

    # ------------------------------------------------------------------ MuJoCo boundary
    def objects_qpos(self) -> np.ndarray:
        """qpos with every free object at its pose (held and absent ones parked); arms at zero.

        Cached, and shared by copies that only moved arms or grippers, so collision checks of
        many arm configurations do not recompute it.
        """
        cached = self._cache.get("objects_qpos")
        if cached is not None:
            return cached
        qpos = np.array(self.model.mj.qpos0, dtype=float)
        for name, obj in self.model.objects.items():
            pose = self.poses.get(name)
            if pose is None:
                pose = obj.parked
            pos, quat = to_xyz_quat(pose)
            qpos[obj.qpos_adr : obj.qpos_adr + 3] = pos
            qpos[obj.qpos_adr + 3 : obj.qpos_adr + 7] = quat
        qpos.setflags(write=False)
        self._cache["objects_qpos"] = qpos
        return qpos


def initial_state(model: KitchenModel, scene: Scene | None = None) -> WorldState:
    """Arms at home, grippers open, every item at its pose in `scene` (default: the model's scene)."""
    scene = model.scene if scene is None else scene
    for item in scene.items:
        if item.name not in model.objects:
            raise KeyError(f"item {item.name!r} of scene {scene.name!r} is not in the model; build_model(scene) first")
    joints = {robot: model.home(robot) for robot in model.robots}
    grippers = {robot: GRIPPER_OPEN for robot in model.robots}
    poses = {}
    for item in scene.items:
        pose = item.pose.matrix()
        pose.setflags(write=False)
        poses[item.name] = pose
    supports = {item.name: item.on for item in scene.items}
    return WorldState(
        model=model,
        joints=MappingProxyType(joints),
        grippers=MappingProxyType(grippers),
        poses=MappingProxyType(poses),
        supports=MappingProxyType(supports),
        attachments=MappingProxyType({}),
        present=frozenset(item.name for item in scene.items),
    )
