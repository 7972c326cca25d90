"""The motion level's view of the world: one compiled kitchen plus its collision checker.

Stages get this small facade instead of reaching into MuJoCo, so a stage reads as planning
logic: "IK of this pose", "is this configuration free", "which pairs collide".
"""

from __future__ import annotations

from typing import Callable, Iterable, NamedTuple

import numpy as np

from vilain_tamp.contract.failures import Part, Parts
from vilain_tamp.motion.planners import Clearance, Resolution, Travel, first_blocked_step
from vilain_tamp.world.collision import CollisionChecker
from vilain_tamp.world.kinematics import UR5eKinematics
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.pose import yaw_of
from vilain_tamp.world.scene.types import Item, Pose
from vilain_tamp.world.state import WorldState
from vilain_tamp.world.sweep import lever_arms_by_link, travel_bound


class PathCollision(NamedTuple):
    """Where a path first collides: the configuration, the pairs in contact there, and the step
    path[step-1] -> path[step] it lies on (0: the path's start)."""

    q: np.ndarray
    pairs: tuple[tuple[str, str], ...]
    step: int


#: Default bound (m) on how far any point of a moving arm, its fingers or what it holds may
#: travel between two collision checks of a motion (world/sweep.py derives the step from it).
MAX_TRAVEL = 0.005


class MotionWorld:
    """A kitchen model and a collision checker, shared by every stage of one plan.

    `max_travel` is the one resolution every motion is checked at (see `resolution`).
    """

    def __init__(self, model: KitchenModel, checker: CollisionChecker | None = None,
                 max_travel: float = MAX_TRAVEL) -> None:
        if not max_travel > 0:
            raise ValueError(f"max_travel: expected a positive distance in metres, got {max_travel}")
        self.model = model
        self.checker = checker if checker is not None else CollisionChecker(model)
        self.scene = model.scene
        self.max_travel = float(max_travel)
        #: (robot, what it holds: (name, grasp bytes) pairs) -> lever arms by link
        self._arms: dict[tuple[str, tuple[tuple[str, bytes], ...]], np.ndarray] = {}

    def kinematics(self, robot: str) -> UR5eKinematics:
        return self.model.kinematics(robot)

    def home(self, robot: str) -> np.ndarray:
        return self.model.home(robot)

    def queries(self) -> int:
        """Collision queries the checker has answered so far (the motion search's counted budget)."""
        return self.checker.queries

    def is_free(self, state: WorldState) -> bool:
        return self.checker.is_collision_free(state)

    def colliding_pairs(self, state: WorldState) -> tuple[tuple[str, str], ...]:
        return tuple((c.body_a, c.body_b) for c in self.checker.collisions(state))

    def part(self, body: str) -> Part:
        """What a body is in the problem's symbols: an arm's link, an item (a food's slices: the
        food), a location's surface or its wall; nothing (the table, a fixture)."""
        model = self.model
        wall_of = model.part_of.get(body)
        if wall_of is not None:
            return Part(location=wall_of, wall=True)
        owner = model.owner(body)
        if owner in model.robots:
            return Part(robot=owner)
        if body in model.objects:
            return Part(item=model.item_of(body))
        if any(loc.name == body for loc in self.scene.locations):
            return Part(location=body)
        return Part()

    def parts(self, pair: tuple[str, str]) -> Parts:
        """`part` of both bodies of a colliding pair, in its order."""
        return self.part(pair[0]), self.part(pair[1])

    def validity(self, state: WorldState, robot: str) -> Callable[[np.ndarray], bool]:
        """`q -> collision free?` for `robot` moving in `state` (the other arm is an obstacle).

        The checker's one-arm fast path: `state` is written into MuJoCo once, each query writes
        only the arm (the same verdict as checking `state.with_joints(robot, q)`)."""
        return self.checker.arm_validity(state, robot)

    def clearance(self, state: WorldState, robot: str) -> Clearance:
        """`q -> clearance` for `robot` moving in `state`: negative in collision (the verdict of
        `validity`), else how far its points may travel from q and stay free (world/clearance.py)."""
        return self.checker.arm_clearance(state, robot)

    def travel(self, state: WorldState, robot: str) -> Travel:
        """`(qa, qb) -> ` six bounds (m), one per link as `clearance` gives them: how far the points
        joint j turns last (world/sweep.py `lever_arms_by_link`) move on that straight step."""
        rows = self.lever_arms_by_link(state, robot)
        return lambda qa, qb: rows @ np.abs(np.asarray(qb, float) - np.asarray(qa, float))

    def lever_arms(self, state: WorldState, robot: str) -> np.ndarray:
        """Per-joint lever arms of `robot` with what it holds in `state` (cached per grasp)."""
        arms: np.ndarray = self.lever_arms_by_link(state, robot).max(axis=0)
        return arms

    def lever_arms_by_link(self, state: WorldState, robot: str) -> np.ndarray:
        """world/sweep.py `lever_arms_by_link` of `robot` with what it holds (cached per grasp)."""
        key = (robot, tuple((n, state.attachments[n].tcp_T_object.tobytes()) for n in state.held_by(robot)))
        rows = self._arms.get(key)
        if rows is None:
            if len(self._arms) > 512:
                self._arms.clear()
            rows = lever_arms_by_link(self.model, state, robot, self.checker.load(state))
            self._arms[key] = rows
        return rows

    def resolution(self, state: WorldState, robot: str, max_travel: float | None = None) -> Resolution:
        """Sub-steps of a joint step so that no point of `robot` or its load moves more than `max_travel`."""
        arms = self.lever_arms(state, robot)
        travel = self.max_travel if max_travel is None else float(max_travel)

        def steps(q0: np.ndarray, q1: np.ndarray) -> int:
            return max(1, int(np.ceil(travel_bound(arms, q0, q1) / travel)))

        return steps

    def first_collision(self, state: WorldState, robot: str, path: Iterable[np.ndarray]) -> PathCollision | None:
        """The one path validator: the first colliding configuration of `robot` along `path`
        (checked at `resolution`, walked by clearance) with its colliding pairs and the step of
        the path it lies on, or None if the path is free."""
        found = first_blocked_step(list(path), self.clearance(state, robot), self.resolution(state, robot),
                                   self.travel(state, robot))
        if found is None:
            return None
        step, bad = found
        return PathCollision(bad, self.colliding_pairs(state.with_joints(robot, bad)), step)

    def item_now(self, state: WorldState, name: str) -> Item:
        """The scene record of an object with its pose in `state` (slices get a synthetic record)."""
        T = state.object_pose(name)
        x, y, z = (float(v) for v in T[:3, 3])
        pose = Pose((x, y, z), yaw_of(T))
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
