"""How far a moving arm is from anything it may not touch: what lets a dense check skip ahead.

A path is checked at configurations a few millimetres apart (world/sweep.py). Far from every
obstacle most of those checks are wasted. If every forbidden pair with a body the arm moves is
at least c apart at q, then every configuration q' with travel bound (world/sweep.py) below c
from q is free too:
- a moving point and a still one: the moving point stays within its travel of where it was;
- two moving points (links, fingers, load of the one arm): their distance depends only on the
  joints between the deepest link they share and themselves (what moves both moves them
  rigidly), and those joints move either point by at most the same travel bound; the fingers
  and the load sit past the last joint, so they move rigidly with the last link.
`CollisionChecker.arm_clearance` answers, for one configuration, both "is it free?" and "how
far may the arm move from here and stay free?", so a path check visits only configurations
that could be in collision and keeps the verdict of checking them all (motion/planners.py
`first_blocked`).

How: a copy of the MuJoCo model (`InflatedModel`) whose moving geoms carry a margin reports every
pair closer than that as a contact with its distance, from MuJoCo's own colliders; each moving
geom stands in as the sphere or capsule around it and each still cylinder or ellipsoid as the
box around it, the shapes whose colliders report near pairs faithfully, and a shape around
another is never farther from anything, so every distance stays a lower bound. The copy
collides only the geoms that move: pairs of still bodies are the same for every q and are
judged once. The verdict comes from the unmodified model whenever a forbidden pair is within
`EXACT_BELOW` of a moving body, so a verdict given is always the plain checker's.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.state import WorldState
from vilain_tamp.world.sweep import link_of_bodies

__all__ = ["LINK_MARGINS", "EXACT_BELOW", "NO_ROW", "SLACK", "STILL", "InflatedModel", "body_links", "pair_rows",
           "still_pairs_touch", "unbounded_movers"]

#: the largest clearance reported (m) for the points each joint turns last: the margins the moving
#: geoms carry in the inflated copy. Larger skips further in free space but makes every query pay
#: for more near pairs; the tool end moves fastest, so it gets more (measured on
#: benchmarks/planning_speed.py).
LINK_MARGINS = (0.03, 0.03, 0.03, 0.03, 0.03, 0.06)
#: a body no joint of the moving arm turns; a pair that bounds no clearance
STILL = NO_ROW = -1
#: a forbidden pair this close to a moving body (m) is judged by the unmodified model
EXACT_BELOW = 0.001
#: taken off every distance MuJoCo reports (m), against its narrow phase's own tolerances
SLACK = 0.0005


class InflatedModel:
    """A copy of the kitchen's MuJoCo model that reports near pairs, set up for one moving set.

    The copy's moving geoms carry margins, so every pair closer than that is a contact with its
    distance. MuJoCo's colliders were measured (random pairs against `mj_geomDistance` and
    against sampled distances) to report every pair within the margin, never farther than it is,
    when one side is a sphere or a capsule and the other a sphere, capsule, box or plane; the box
    pair and the general convex collider (cylinders, ellipsoids) miss some. So for a moving set
    every moving geom is replaced by the sphere or capsule around it and every still cylinder or
    ellipsoid by the box around it: a shape around another is never farther from anything, so
    every distance stays a lower bound. Only pairs with a moving geom collide (`use_for`); pairs
    of still bodies are the same for every configuration. Kinematics still runs on the original
    model: only shapes, sizes and bounds differ here, never poses.
    """

    def __init__(self, original: mujoco.MjModel, margins: tuple[float, ...] = LINK_MARGINS) -> None:
        self.margins = np.asarray(margins, float)
        self.model = copy.copy(original)
        # a mesh or height field has no stand-in here; explicit <pair>s carry margins of their own
        self.supported = bool(np.isin(original.geom_type, _SHAPES).all()) and original.npair == 0
        self.moving_shape, self._long_axis, moving_growth = _around(original, moving=True)
        self.still_shape, _, still_growth = _around(original, moving=False)
        # the midphase culls a body's geoms by the boxes of its bounding volume hierarchy, made
        # at compile time without margins or stand-ins (measured: a forearm 2.3 cm from a
        # gripper went unseen); every box of a body grows by the most a stand-in of one of its
        # geoms outgrows the geom, plus the largest margin
        grow = np.maximum(moving_growth, still_growth) + float(self.margins.max())
        for body in range(original.nbody):
            first, count = int(original.body_bvhadr[body]), int(original.body_bvhnum[body])
            geoms = original.geom_bodyid == body
            if first >= 0 and count and geoms.any():
                self.model.bvh_aabb[first:first + count, 3:] += float(grow[geoms].max())
        self._solid = solid_geoms(original)
        self._for: np.ndarray | None = None
        self._turned: tuple | None = None  # moving boxes whose capsule lies along x or y, and how to turn them

    def use_for(self, geom_links: np.ndarray) -> mujoco.MjModel:
        """The copy shaped and filtered for this moving set (per geom: the joint that turns it
        last, STILL if none); calling it again with the same array leaves the copy as it is.
        A moving geom carries its link's margin, a still one none (a pair's margin is the larger
        of its two, and pairs of still geoms never collide here)."""
        if self._for is not geom_links:
            moving_geoms = geom_links != STILL
            m, pick = self.model, moving_geoms[:, None]
            m.geom_margin[:] = np.where(moving_geoms, self.margins[np.maximum(geom_links, 0)], 0.0)
            m.geom_type[:] = np.where(moving_geoms, self.moving_shape[0], self.still_shape[0])
            m.geom_size[:] = np.where(pick, self.moving_shape[1], self.still_shape[1])
            m.geom_aabb[:] = np.where(pick, self.moving_shape[2], self.still_shape[2])
            m.geom_rbound[:] = np.where(moving_geoms, self.moving_shape[3], self.still_shape[3])
            # a moving geom has type and affinity bit 1, a still one type bit 2 only: two still
            # geoms never match ((2 & 1) == 0), a moving one meets every solid geom
            m.geom_contype[:] = np.where(self._solid, np.where(moving_geoms, 1, 2), 0)
            m.geom_conaffinity[:] = np.where(self._solid, 1, 0)
            idx = np.flatnonzero(moving_geoms & (self._long_axis != 2))
            # per turned geom, the order of its frame's nine entries (fancy index: rows, entries)
            self._turned = (idx, (np.arange(idx.size)[:, None], np.array([_TURN[int(a)] for a in self._long_axis[idx]],
                                                                         dtype=int).reshape(idx.size, 9))) if idx.size else None
            self._for = geom_links
        return self.model

    def collide(self, geom_links: np.ndarray, data: mujoco.MjData) -> None:
        """`mj_collision` of the copy set up for `geom_links` on `data` (kinematics done with
        the original model). A capsule's axis is its geom's z; for a moving box longest along x
        or y the geom's frame is turned (a cyclic swap of its axes) for this call only."""
        model = self.use_for(geom_links)
        turned = self._turned
        if not turned:
            mujoco.mj_collision(model, data)
            return
        xmat = data.geom_xmat
        idx, order = turned
        frames = xmat[idx]  # fancy indexing copies
        xmat[idx] = frames[order]
        try:
            mujoco.mj_collision(model, data)
        finally:
            xmat[idx] = frames


_G = mujoco.mjtGeom
PLANE, SPHERE, CAPSULE, ELLIPSOID, CYLINDER, BOX = (int(_G.mjGEOM_PLANE), int(_G.mjGEOM_SPHERE), int(_G.mjGEOM_CAPSULE),
                                                   int(_G.mjGEOM_ELLIPSOID), int(_G.mjGEOM_CYLINDER), int(_G.mjGEOM_BOX))
_SHAPES = [PLANE, SPHERE, CAPSULE, ELLIPSOID, CYLINDER, BOX]


#: the order of a row-major 3x3 frame's nine entries that swaps its columns cyclically so that
#: its z axis is the old x (0) or y (1) axis
_TURN = {axis: [3 * r + c for r in range(3) for c in order] for axis, order in ((0, (1, 2, 0)), (1, (2, 0, 1)))}


def _around(original: mujoco.MjModel, moving: bool) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
                                                               np.ndarray, np.ndarray]:
    """(type, size, aabb, rbound) of every geom's stand-in, the axis each stand-in capsule lies
    along (2: the geom's z; 0, 1: x or y, see `InflatedModel.collide`), and how far at most the
    stand-in reaches past its geom: for a moving geom the sphere or capsule around it, for a
    still one the box around a cylinder or an ellipsoid, else itself.

    Around a box: the capsule along its longest axis, of half-length that half-size and radius
    the hypotenuse of the other two; around a cylinder (r, h) the capsule (r, h), or the box
    (r, r, h); around an ellipsoid the sphere of its largest semi-axis, or the box of its axes.
    """
    types = original.geom_type.copy()
    size = original.geom_size.copy()
    aabb = original.geom_aabb.copy()
    rbound = original.geom_rbound.copy()
    axis = np.full(original.ngeom, 2)
    growth = np.zeros(original.ngeom)  # every stand-in lies within this distance of its geom
    for g in range(original.ngeom):
        kind, (a, b, c) = int(types[g]), size[g]
        if moving and kind == BOX:
            axis[g] = int(np.argmax((a, b, c))) if max(a, b) > c else 2
            h = float((a, b, c)[axis[g]])
            r = float(np.hypot(*[v for k, v in enumerate((a, b, c)) if k != axis[g]]))
            types[g], size[g], aabb[g, 3:], rbound[g], growth[g] = CAPSULE, (r, h, 0.0), (r, r, h + r), r + h, r
        elif moving and kind == CYLINDER:
            r, h = float(a), float(b)
            types[g], size[g], aabb[g, 3:], rbound[g], growth[g] = CAPSULE, (r, h, 0.0), (r, r, h + r), r + h, r
        elif moving and kind == ELLIPSOID:
            r = float(max(a, b, c))
            types[g], size[g], aabb[g, 3:], rbound[g], growth[g] = SPHERE, (r, 0.0, 0.0), (r, r, r), r, r
        elif not moving and kind == CYLINDER:
            types[g], size[g], aabb[g, 3:], rbound[g], growth[g] = BOX, (a, a, b), (a, a, b), float(np.sqrt(2 * a * a + b * b)), a
        elif not moving and kind == ELLIPSOID:
            r = float(np.sqrt(a * a + b * b + c * c))
            types[g], size[g], aabb[g, 3:], rbound[g], growth[g] = BOX, (a, b, c), (a, b, c), r, r
    return (types, size, aabb, rbound), axis, growth


def body_links(model: KitchenModel, state: WorldState, robot: str) -> np.ndarray:
    """int8 over body ids: for each body `robot` moves in `state` (its links past the base, the
    gripper, what it holds) the joint 0..5 that turns it last, STILL (-1) for the rest."""
    out = np.full(model.mj.nbody, STILL, dtype=np.int8)
    for body, joint in link_of_bodies(model, state, robot).items():
        out[body] = joint
    return out


def solid_geoms(m: mujoco.MjModel) -> np.ndarray:
    """Boolean over geoms: those that take part in collisions (visual geoms have no type bits)."""
    return (m.geom_contype != 0) | (m.geom_conaffinity != 0)


def unbounded_movers(model: KitchenModel, links: np.ndarray) -> list[str]:
    """Bodies with collision geometry that ride on a moving body in the kinematic tree but are
    not among `links` (so no lever arm bounds how far they move): none in the kitchen models; a
    clearance is given only when there are none (`CollisionChecker.arm_clearance`)."""
    m = model.mj
    solid = np.zeros(m.nbody, dtype=bool)
    solid[model.geom_body[solid_geoms(m)]] = True
    out = []
    for body in range(1, m.nbody):
        if links[body] != STILL or not solid[body]:
            continue
        parent = int(m.body_parentid[body])
        while parent > 0 and links[parent] == STILL:
            parent = int(m.body_parentid[parent])
        if parent > 0:
            out.append(model.body_names[body])
    return out


def pair_rows(allowed: np.ndarray, links: np.ndarray, geom_body: np.ndarray) -> np.ndarray:
    """ngeom x ngeom int8: for a pair of geoms that may not touch and of which one moves, the
    joint turning the deeper of the two last (the row of world/sweep.py `lever_arms_by_link`
    whose travel bounds how fast they can close in); NO_ROW for pairs that may touch or both
    stay put."""
    deeper = np.maximum(links[:, None], links[None, :])
    by_body = np.where(allowed, NO_ROW, deeper).astype(np.int8)
    return by_body[geom_body[:, None], geom_body[None, :]]


def still_pairs_touch(allowed: np.ndarray, links: np.ndarray, contact_bodies: np.ndarray, dist: np.ndarray,
                      tolerance: float) -> bool:
    """Whether, among the contacts of the unmodified model, two still bodies that may not touch
    penetrate by more than `tolerance` (then every configuration of the arm is in collision)."""
    a, b = contact_bodies[:, 0], contact_bodies[:, 1]
    still = (links[a] == STILL) & (links[b] == STILL) & ~allowed[a, b]
    return bool((still & (dist < -tolerance)).any())
