"""The motion level's view of the world: one compiled kitchen plus its collision checker.

Stages get this small facade instead of reaching into MuJoCo, so a stage reads as planning
logic: "IK of this pose", "is this configuration free", "which pairs collide".
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from vilain_tamp.world.collision import CollisionChecker
from vilain_tamp.world.kinematics import UR5eKinematics
from vilain_tamp.world.model import KitchenModel
from vilain_tamp.world.pose import yaw_of
from vilain_tamp.world.scene import Item, Pose
from vilain_tamp.world.state import WorldState


class MotionWorld:
    """A kitchen model and a collision checker, shared by every stage of one plan."""

    def __init__(self, model: KitchenModel, checker: CollisionChecker | None = None) -> None:
        self.model = model
        self.checker = checker if checker is not None else CollisionChecker(model)
        self.scene = model.scene

    def kinematics(self, robot: str) -> UR5eKinematics:
        return self.model.kinematics(robot)

    def home(self, robot: str) -> np.ndarray:
        return self.model.home(robot)

    def is_free(self, state: WorldState) -> bool:
        return self.checker.is_collision_free(state)

    def colliding_pairs(self, state: WorldState) -> tuple[tuple[str, str], ...]:
        return tuple((c.body_a, c.body_b) for c in self.checker.collisions(state))

    def validity(self, state: WorldState, robot: str) -> Callable[[np.ndarray], bool]:
        """`q -> collision free?` for `robot` moving in `state` (the other arm is an obstacle)."""
        checker = self.checker

        def is_valid(q: np.ndarray) -> bool:
            return checker.is_collision_free(state.with_joints(robot, q))

        return is_valid

    def item_now(self, state: WorldState, name: str) -> Item:
        """The scene record of an object with its pose in `state` (slices get a synthetic record)."""
        T = state.object_pose(name)
        pose = Pose(tuple(float(v) for v in T[:3, 3]), yaw_of(T))  # type: ignore[arg-type]
        if self.scene.has(name):
            record = self.scene.item(name)
            return Item(record.name, record.kind, record.shape, record.size, record.rgba, pose, record.on, record.parts)
        obj = self.model.objects[name]
        return Item(name, "food", obj.shape, obj.size, obj.rgba, pose, state.support_of(name) or "table")

    def support_surface(self, state: WorldState, name: str) -> float:
        """Height of the surface the object stands on now (table top if unknown)."""
        support = state.support_of(name)
        if support and self.scene.has(support):
            try:
                return self.scene.location(support).surface_z
            except KeyError:
                return self.scene.fixture(support).top_z
        return self.scene.fixture("table").top_z if self.scene.has("table") else 0.77
