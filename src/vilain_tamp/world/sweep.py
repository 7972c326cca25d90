"""How far any point of a moving arm can travel in a joint-space step: the bound behind dense checks.

A path is checked at discrete configurations; between two checks a link, a finger or a held
object must not move so far that it could pass through an obstacle unseen. For a straight
joint-space step Δq of a serial arm, the velocity of a point x carried by the arm is
Σ_i q̇_i ω_i × (x − p_i), where p_i lies on joint i's axis, so the distance x travels is at most
Σ_i R_i |Δq_i|, with R_i an upper bound on |x − p_i| over every point x that joint i moves.

R_i must hold in every configuration, so it is built from lengths the joints cannot change:
- the distance between the anchors of joints k and k+1 is fixed (joint k+1's axis is fixed in
  the body that joint k turns), so the anchor of joint j is within Σ_{k=i}^{j-1} L_k of joint i;
- a geom on the body joint j turns stays within |c − p_j| + r of p_j (its centre c is rigid in
  that body, r is MuJoCo's bounding-sphere radius `geom_rbound`);
- a finger slides, so half the gripper's stroke is added for the finger geoms;
- a held object is rigid in the TCP frame, so it counts as a geom on the last link.
R_i is the largest such bound over the geoms joint i moves. Dividing Σ R_i |Δq_i| by the allowed
travel (5 mm by default) gives the number of checks a step needs.
"""

from __future__ import annotations

import mujoco
import numpy as np

from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.robots import GRIPPER_OPEN
from vilain_tamp.world.state import WorldState

__all__ = ["lever_arms", "lever_arms_by_link", "link_of_bodies", "travel_bound"]


def lever_arms(model: KitchenModel, state: WorldState, robot: str, loaded: mujoco.MjData | None = None) -> np.ndarray:
    """R_0..R_5 (metres) for `robot` carrying what it holds in `state` (see the module docstring).

    `loaded`: an MjData into which `state` has already been written (saves a write).
    """
    return lever_arms_by_link(model, state, robot, loaded).max(axis=0)


def lever_arms_by_link(model: KitchenModel, state: WorldState, robot: str,
                       loaded: mujoco.MjData | None = None) -> np.ndarray:
    """6 x 6: row j holds R_0..R_5 for the points joint j turns last (row 5: the last link, the
    gripper, its fingers and the load), zero past j. `lever_arms` is the largest of each column.

    Why rows: a point near the base moves far less than the tool for the same joint step, so a
    clearance measured at one link allows a longer step than the whole arm's bound does
    (world/clearance.py). Two points of the arm come closer by at most the row of the one
    deeper in the chain (what moves both moves them rigidly).
    """
    m = model.mj
    d = loaded if loaded is not None else StateWriter(model).write(state, mujoco.MjData(m))
    links = model.arm_links(robot)  # base, then the body each of the six joints turns
    joint_ids = [int(m.body_jntadr[model.body_id(link)]) for link in links[1:]]
    anchors = np.array([d.xanchor[j] for j in joint_ids])
    chain = np.linalg.norm(np.diff(anchors, axis=0), axis=1)  # L_0..L_4, fixed by construction
    reach_to = np.zeros((6, 6))  # reach_to[i, j]: bound on |p_j - p_i| for j >= i
    for i in range(6):
        for j in range(i + 1, 6):
            reach_to[i, j] = reach_to[i, j - 1] + chain[j - 1]
    rows = np.zeros((6, 6))
    for j, geoms, extra in _link_groups(model, state, robot):
        if not geoms:
            continue
        local = max(float(np.linalg.norm(d.geom_xpos[g] - anchors[j])) + float(m.geom_rbound[g]) for g in geoms) + extra
        for i in range(j + 1):
            rows[j, i] = max(rows[j, i], reach_to[i, j] + local)
    return rows


def link_of_bodies(model: KitchenModel, state: WorldState, robot: str) -> dict[int, int]:
    """Body id -> the joint (0..5) that turns it last, for every body `robot` moves in `state`."""
    return {model.body_id(part): j for j, names, _ in _link_groups(model, state, robot, by_name=True)
            for name in names for part in model.expand(name)}


def _link_groups(model: KitchenModel, state: WorldState, robot: str, by_name: bool = False) -> list[tuple[int, list, float]]:
    """(joint that turns them last, geom ids (or body names), extra travel) of what `robot` moves."""
    links = model.arm_links(robot)
    gripper = model.gripper_links(robot)
    named: list[tuple[int, str, float]] = [(b, link, 0.0) for b, link in enumerate(links[1:])]
    named.append((5, gripper[0], 0.0))
    named += [(5, finger, GRIPPER_OPEN / 2) for finger in gripper[1:]]  # a finger slides half the stroke
    named += [(5, name, 0.0) for name in state.held_by(robot)]  # a load is rigid in the TCP frame
    if by_name:
        return [(j, [name], extra) for j, name, extra in named]
    return [(j, list(model.geoms_of(name)), extra) for j, name, extra in named]


def travel_bound(arms: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> float:
    """Upper bound (m) on how far any point moves along the straight joint step q0 -> q1."""
    return float(np.dot(arms, np.abs(np.asarray(q1, float) - np.asarray(q0, float))))
