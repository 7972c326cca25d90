"""Collision queries on a WorldState: which named bodies touch that may not, and how far apart two are.

The motion planner asks "is this state collision free?" thousands of times per plan, so the fast
path does the minimum: write qpos, `mj_kinematics`, `mj_collision`, then one vectorised lookup of
the contacts in a boolean allowed-collision mask. `collisions()` gives the same answer with names
and penetration depths, for failure feedback ("a_bot_upper_arm_link touches b_bot_wrist_2_link").
`arm_validity(state, robot)` is the query of a search that moves one arm: the state is written
into MuJoCo once, then each configuration writes only that arm's joints and its load
(world/mjsync.py `write_arm`), with the same verdict as `is_collision_free(state.with_joints(...))`.

Allowed by default (the AllowedCollisionMatrix defaults): adjacent links of an arm and the
gripper's own parts (also excluded inside MuJoCo), a held object with the holding robot's gripper
(base and fingers), a free object with what it stands on, a food with its own slices. Static
bodies (table, locations, robot bases and pedestals) never collide with each other in MuJoCo.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable

import mujoco
import numpy as np

from vilain_tamp.world.clearance import (
    EXACT_BELOW,
    SLACK,
    InflatedModel,
    body_links,
    pair_rows,
    still_pairs_touch,
    unbounded_movers,
)
from vilain_tamp.world.mjsync import ArmMotion, StateWriter
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.model.robots import default_allowed_link_pairs
from vilain_tamp.world.pose import read_only
from vilain_tamp.world.state import WorldState

__all__ = ["AllowedCollisionMatrix", "CollisionChecker", "CollisionPair"]


@dataclass(frozen=True, order=True)
class CollisionPair:
    """Two bodies in contact that may not touch; names sorted, penetration in metres (>= 0)."""

    body_a: str
    body_b: str
    penetration: float


class AllowedCollisionMatrix:
    """An immutable set of body-name pairs that may touch. A robot name stands for all its links."""

    def __init__(self, pairs: Iterable[tuple[str, str]] = ()) -> None:
        self._pairs: frozenset[frozenset[str]] = frozenset(frozenset(p) for p in pairs)

    @staticmethod
    def defaults(model: KitchenModel) -> "AllowedCollisionMatrix":
        """What may always touch: adjacent links and gripper parts of every robot, each food with
        its slices, each location with the fixture it stands on, fixtures and robot bases with the
        table. (Static pairs never produce contacts in MuJoCo anyway; they are listed so the
        matrix answers questions about them truthfully.)"""
        pairs: list[tuple[str, str]] = []
        for robot in model.robots:
            pairs += default_allowed_link_pairs(robot)
        for name, obj in model.objects.items():
            if obj.source is not None:
                pairs.append((obj.source, name))
        scene = model.scene
        tables = [f.name for f in scene.fixtures if f.kind == "table"]
        for location in scene.locations:
            pairs.append((location.name, location.on))
        for table in tables:
            pairs += [(f.name, table) for f in scene.fixtures if f.name != table]
            pairs += [(model.arm_links(robot)[0], table) for robot in model.robots]
        return AllowedCollisionMatrix(pairs)

    @staticmethod
    def for_state(state: WorldState, base: "AllowedCollisionMatrix | None" = None) -> "AllowedCollisionMatrix":
        """The full matrix in force for `state`: `base` (default: the defaults) plus what the state
        adds: each free object with what it stands on, each held object with the holding
        gripper's base and fingers, and the state's extra pairs."""
        matrix = base if base is not None else AllowedCollisionMatrix.defaults(state.model)
        out = AllowedCollisionMatrix()
        out._pairs = matrix._pairs | {frozenset(p) for p in state_allowed_pairs(state)}
        return out

    def allow(self, a: str, b: str) -> "AllowedCollisionMatrix":
        """Copy with the pair (a, b) allowed."""
        new = AllowedCollisionMatrix()
        new._pairs = self._pairs | {frozenset((a, b))}
        return new

    def is_allowed(self, a: str, b: str) -> bool:
        """True if this matrix lists the pair (either order)."""
        return frozenset((a, b)) in self._pairs

    def pairs(self) -> list[tuple[str, str]]:
        """The pairs, each sorted, in sorted order."""
        out = []
        for p in self._pairs:
            names = sorted(p)
            out.append((names[0], names[-1]))
        return sorted(out)

    def __len__(self) -> int:
        return len(self._pairs)

    def __contains__(self, pair: object) -> bool:
        return isinstance(pair, tuple) and len(pair) == 2 and self.is_allowed(*pair)

    def mask(self, model: KitchenModel) -> np.ndarray:
        """Boolean nbody x nbody matrix of the allowed body-id pairs (symmetric)."""
        n = model.mj.nbody
        out = np.zeros((n, n), dtype=bool)
        for pair in self._pairs:
            names = sorted(pair)
            a, b = names[0], names[-1]
            for x in model.expand(a):
                for y in model.expand(b):
                    i, j = model.body_id(x), model.body_id(y)
                    out[i, j] = out[j, i] = True
        return out


def _joint_values(q: np.ndarray, robot: str) -> np.ndarray:
    """`q` as six finite floats, refused as `WorldState.with_joints` refuses it (ValueError)."""
    out = np.asarray(q, dtype=float)
    if out.shape != (6,) or not math.isfinite(out.dot(out)):  # cheap test; the exact one below
        if out.shape == (6,) and np.isfinite(out).all():
            return out  # finite, only large enough to overflow the square
        out = np.array(q, dtype=float)
        if out.shape != (6,):
            raise ValueError(f"joint values of {robot}: expected shape (6,), got {out.shape}")
        raise ValueError(f"joint values of {robot}: expected finite numbers")
    return out


def state_allowed_pairs(state: WorldState) -> list[tuple[str, str]]:
    """The pairs a state adds to the defaults: supports, grasps, and its extra pairs."""
    model = state.model
    pairs: list[tuple[str, str]] = []
    for name, support in state.supports.items():
        pairs.append((name, support))
    for name, attachment in state.attachments.items():
        for link in model.gripper_links(attachment.robot):
            pairs.append((name, link))
    for pair in state.allowed:
        names = sorted(pair)
        pairs.append((names[0], names[-1]))
    return pairs


#: the six rows of a clearance, as a column for comparing with each contact's row
ROW_IDS = np.arange(6)[:, None]


class CollisionChecker:
    """Collision and distance queries for states of one KitchenModel (owns a private MjData).

    `tolerance`: contacts that penetrate less than this (metres) are ignored, so objects placed
    exactly on a surface or fingers exactly touching do not count. Not thread safe: use one
    checker per thread.
    """

    def __init__(self, model: KitchenModel, acm: AllowedCollisionMatrix | None = None, tolerance: float = 1e-5) -> None:
        self.model = model
        self.acm = acm if acm is not None else AllowedCollisionMatrix.defaults(model)
        self.tolerance = float(tolerance)
        self._m = model.mj
        self._d = mujoco.MjData(self._m)
        self._static_mask = self.acm.mask(model)
        self._geom_body = model.geom_body
        self._writer = StateWriter(model)
        # what the MjData holds: a state, and the arm write_arm may have moved away from it (or None)
        self._held: WorldState | None = None
        self._moved: str | None = None
        self._inflated: InflatedModel | None = None  # made by the first arm_clearance
        #: collision queries answered so far: one per `mj_collision` run for a query (the motion
        #: search's counted budget reads it; the set-up of a state's clearance plan, kept with the
        #: state, is not counted, so the count does not depend on what an earlier search left)
        self.queries = 0

    # ------------------------------------------------------------------ setting a state
    def load(self, state: WorldState) -> mujoco.MjData:
        """Write `state` into the checker's MjData and compute body and geom poses (mj_kinematics)."""
        self._held, self._moved = None, None  # in case the write fails half way
        self._writer.write(state, self._d)
        self._held = state
        return self._d

    def _allowed_mask(self, state: WorldState) -> np.ndarray:
        mask = state._cache.get("allowed_mask")
        if mask is None or mask[1] is not self:
            extra = state_allowed_pairs(state)
            if extra:
                full = self._static_mask | AllowedCollisionMatrix(extra).mask(self.model)
            else:
                full = self._static_mask
            mask = (full, self)
            state._cache["allowed_mask"] = mask
        return mask[0]

    # ------------------------------------------------------------------ queries
    def is_collision_free(self, state: WorldState) -> bool:
        """True if no two bodies that may not touch penetrate by more than the tolerance."""
        self.load(state)
        return self._free_as_loaded(state)

    def arm_validity(self, state: WorldState, robot: str) -> Callable[[np.ndarray], bool]:
        """`q -> is_collision_free(state.with_joints(robot, q))`, without building states.

        `state` is written once (again only when another query wrote something else in between),
        then each query writes `robot`'s joints and what it carries, and runs mj_kinematics and
        mj_collision. The allowed-contact mask does not depend on joints: it is `state`'s.
        """
        motion = self._writer.arm_motion(state, robot)

        def is_valid(q: np.ndarray) -> bool:
            self._place_arm(state, motion, _joint_values(q, robot))
            return self._free_as_loaded(state)

        return is_valid

    def arm_clearance(self, state: WorldState, robot: str) -> Callable[[np.ndarray], np.ndarray]:
        """`q -> clearance`, six distances (m), one per link: all negative when
        `state.with_joints(robot, q)` is in collision (the verdict of `arm_validity`), else entry
        j is how far the points joint j turns last (world/sweep.py `lever_arms_by_link`) may
        travel from `q` with the state collision free (world/clearance.py), at most its margin.

        The inflated model collides only the geoms `robot` moves with the rest: pairs of bodies
        that stay put are judged once for the state (they penetrate for every q or for none).
        """
        if self._inflated is None:
            self._inflated = InflatedModel(self._m)
        inflated = self._inflated
        rows, movers, blocked, walkable = self._clearance_plan(state, robot)
        motion = self._writer.arm_motion(state, robot)
        data = self._d
        # every answer is a lower bound less SLACK, the margins too (MuJoCo's tolerances also
        # decide whether a pair counts as closer than its margin); read-only, as they are shared
        far = read_only(np.maximum(inflated.margins - SLACK, 0.0) if walkable else np.zeros(6))
        far_column = far[:, None] + SLACK
        collision = read_only(np.full(6, -1.0))

        def clearance(q: np.ndarray) -> np.ndarray:
            q = _joint_values(q, robot)
            if blocked:
                return collision
            self._place_arm(state, motion, q)
            if not walkable:  # what the stand-ins do not cover: the plain verdict, no skipping
                return far if self._free_as_loaded(state) else collision
            self.queries += 1
            inflated.collide(movers, data)
            if data.ncon == 0:
                return far
            geoms = data.contact.geom
            # per row, the nearest contact of that row: a (6 x contacts) table, min along contacts
            by_row = np.where(rows[geoms[:, 0], geoms[:, 1]] == ROW_IDS, data.contact.dist, far_column).min(axis=1)
            # judged by the unmodified model: any forbidden pair this close to a moving body (a
            # NaN distance, which no comparison passes, too)
            if not (by_row >= EXACT_BELOW).all() and not self._free_as_loaded(state):
                return collision
            return np.fmax(by_row - SLACK, 0.0)  # a NaN distance counts as touching: fmax gives 0 (and costs a tenth of nan_to_num)

        return clearance

    def _clearance_plan(self, state: WorldState, robot: str) -> tuple[np.ndarray, np.ndarray, bool, bool]:
        """What `arm_clearance` needs for `robot` moving in `state`, kept with the state: the row
        of each geom pair (world/clearance.py `pair_rows`), which geoms move, whether two bodies
        that stay put already touch where they may not (then every q is in collision), and
        whether a clearance may be given at all (the stand-ins cover every shape, and every body
        the arm carries in its tree is one the lever arms bound)."""
        key = ("clearance_plan", robot)
        cached = state._cache.get(key)
        if cached is None or cached[1] is not self:
            links = body_links(self.model, state, robot)
            allowed = self._allowed_mask(state)
            data = self.load(state)
            mujoco.mj_collision(self._m, data)
            blocked = still_pairs_touch(allowed, links, self._geom_body[data.contact.geom], data.contact.dist, self.tolerance)
            walkable = self._inflated is not None and self._inflated.supported and not unbounded_movers(self.model, links)
            cached = ((pair_rows(allowed, links, self._geom_body), links[self._geom_body], blocked, walkable), self)
            state._cache[key] = cached
        return cached[0]

    def _place_arm(self, state: WorldState, motion: ArmMotion, q: np.ndarray) -> None:
        """Make the MjData hold `state` with `motion.robot` at `q`: the state is written again
        only when another query wrote something else in between, then only the arm moves."""
        if self._held is not state or (self._moved is not None and self._moved != motion.robot):
            self.load(state)
        self._moved = motion.robot
        self._writer.write_arm(motion, q, self._d)

    def _free_as_loaded(self, state: WorldState) -> bool:
        """The verdict for what the MjData holds now (kinematics done), judged with `state`'s mask."""
        d = self._d
        self.queries += 1
        mujoco.mj_collision(self._m, d)
        n = d.ncon
        if n == 0:
            return True
        contact = d.contact
        dist = contact.dist
        deep = dist < -self.tolerance
        if not deep.any():
            return True
        bodies = self._geom_body[contact.geom[deep]]
        allowed = self._allowed_mask(state)
        return bool(allowed[bodies[:, 0], bodies[:, 1]].all())

    def collisions(self, state: WorldState, involving: str | None = None) -> list[CollisionPair]:
        """All pairs in forbidden contact, sorted by names; `involving` keeps pairs with that body/robot."""
        d = self.load(state)
        self.queries += 1
        mujoco.mj_collision(self._m, d)
        if d.ncon == 0:
            return []
        allowed = self._allowed_mask(state)
        worst: dict[tuple[str, str], float] = {}
        contact = d.contact
        geoms = np.array(contact.geom)
        dists = np.array(contact.dist)
        names = self.model.body_names
        keep = None if involving is None else set(self.model.expand(involving))
        for (g1, g2), dist in zip(geoms, dists):
            if dist >= -self.tolerance:
                continue
            b1, b2 = int(self._geom_body[g1]), int(self._geom_body[g2])
            if allowed[b1, b2]:
                continue
            a, b = sorted((names[b1], names[b2]))
            if keep is not None and a not in keep and b not in keep:
                continue
            worst[(a, b)] = max(worst.get((a, b), 0.0), float(-dist))
        return [CollisionPair(a, b, pen) for (a, b), pen in sorted(worst.items())]

    def distance(self, state: WorldState, body_a: str, body_b: str, max_distance: float = 10.0) -> float:
        """Smallest signed distance between two bodies (or robots); negative if they penetrate.

        Distances beyond `max_distance` are reported as `max_distance`.
        """
        d = self.load(state)
        geoms_a = [g for name in self.model.expand(body_a) for g in self.model.geoms_of(name)]
        geoms_b = [g for name in self.model.expand(body_b) for g in self.model.geoms_of(name)]
        if not geoms_a or not geoms_b:
            raise ValueError(f"no collision geometry on {body_a!r} or {body_b!r}")
        best = float(max_distance)
        for ga in geoms_a:
            for gb in geoms_b:
                if ga == gb:
                    continue
                best = min(best, float(mujoco.mj_geomDistance(self._m, d, ga, gb, best, None)))
        return best
