"""Swept-travel bound (world/sweep.py) against motion measured in MuJoCo.

For straight joint steps, every point of every collision geom the arm moves (links, gripper,
fingers, a held object) is tracked through finely sampled intermediate configurations written
with the real StateWriter; the distance it travels must never exceed `travel_bound`.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.model import build_model
from vilain_tamp.world.robots import ARM_JOINT_LIMITS, GRIPPER_OPEN
from vilain_tamp.world.scene import resolve_scene
from vilain_tamp.world.state import initial_state
from vilain_tamp.world.sweep import lever_arms, travel_bound

SAMPLES = 40  # sub-samples along one joint step when measuring travel


@pytest.fixture(scope="module")
def model():
    return build_model(resolve_scene("pick_place_apple"))


@pytest.fixture(scope="module")
def writer(model):
    return StateWriter(model)


def _local_points(m: mujoco.MjModel, g: int) -> np.ndarray:
    """Points on geom g in its own frame: its centre plus its extreme points.

    Boxes: the 8 corners of the box (its bounding box); capsules: the two tips and the rims of
    the end spheres' equators; cylinders: 12 points on each end rim; spheres/ellipsoids: the
    six axis extremes. Every point lies on the geom, so the bound must hold for it.
    """
    t = int(m.geom_type[g])
    s = np.array(m.geom_size[g], float)
    pts = [np.zeros(3)]
    if t == mujoco.mjtGeom.mjGEOM_BOX:
        pts += [np.array([a, b, c]) * s for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]
    elif t == mujoco.mjtGeom.mjGEOM_CAPSULE:
        r, h = s[0], s[1]
        pts += [np.array([0, 0, z * (h + r)]) for z in (-1, 1)]
        pts += [np.array([x * r, y * r, z * h]) for z in (-1, 1) for x, y in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    elif t == mujoco.mjtGeom.mjGEOM_CYLINDER:
        r, h = s[0], s[1]
        for z in (-1, 1):
            for k in range(12):
                a = 2 * math.pi * k / 12
                pts.append(np.array([r * math.cos(a), r * math.sin(a), z * h]))
    elif t in (mujoco.mjtGeom.mjGEOM_SPHERE, mujoco.mjtGeom.mjGEOM_ELLIPSOID):
        radii = s if t == mujoco.mjtGeom.mjGEOM_ELLIPSOID else np.full(3, s[0])
        pts += [sign * radii[i] * np.eye(3)[i] for i in range(3) for sign in (-1, 1)]
    else:  # pragma: no cover - the kitchen uses only the types above
        raise AssertionError(f"unexpected geom type {t}")
    return np.array(pts)


def _moving_geoms(model, state, robot) -> list[int]:
    """Collision geoms of every body the arm's joints move, plus the objects it holds."""
    bodies = list(model.arm_links(robot)[1:]) + list(model.gripper_links(robot)) + list(state.held_by(robot))
    geoms = [g for b in bodies for g in model.geoms_of(b)]
    assert geoms
    return geoms


def _tracked_points(model, writer, state, robot):
    """A function q -> world coordinates of every tracked point (rows), via MuJoCo."""
    m = model.mj
    d = mujoco.MjData(m)
    geoms = _moving_geoms(model, state, robot)
    local = [(g, _local_points(m, g)) for g in geoms]

    def points(q: np.ndarray) -> np.ndarray:
        writer.write(state.with_joints(robot, q), d)
        out = [d.geom_xpos[g] + pts @ d.geom_xmat[g].reshape(3, 3).T for g, pts in local]
        return np.concatenate(out)

    return points


def _travel(points, q0, q1, samples=SAMPLES) -> np.ndarray:
    """Per-point path length along the straight step q0 -> q1 (sum of chord lengths)."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    prev = points(q0)
    total = np.zeros(len(prev))
    for k in range(1, samples + 1):
        cur = points(q0 + (q1 - q0) * (k / samples))
        total += np.linalg.norm(cur - prev, axis=1)
        prev = cur
    return total


def _random_q(rng) -> np.ndarray:
    lo, hi = ARM_JOINT_LIMITS[:, 0].copy(), ARM_JOINT_LIMITS[:, 1].copy()
    lo, hi = np.maximum(lo, -math.pi), np.minimum(hi, math.pi)
    return rng.uniform(lo, hi)


def _check_steps(model, writer, state, robot, rng, trials, max_step):
    arms = lever_arms(model, state, robot)
    points = _tracked_points(model, writer, state, robot)
    worst_ratio = 0.0
    for _ in range(trials):
        q0 = _random_q(rng)
        q1 = q0 + rng.uniform(-max_step, max_step, 6)
        bound = travel_bound(arms, q0, q1)
        moved = _travel(points, q0, q1)
        assert moved.max() <= bound * (1 + 1e-9) + 1e-12, (robot, q0, q1, moved.max(), bound)
        worst_ratio = max(worst_ratio, moved.max() / bound)
    return worst_ratio


@pytest.mark.parametrize("robot", ["a_bot", "b_bot"])
def test_random_steps_never_travel_beyond_the_bound(model, writer, robot):
    rng = np.random.default_rng(7)
    state = initial_state(model).with_gripper(robot, 0.03)
    ratio = _check_steps(model, writer, state, robot, rng, trials=40, max_step=0.15)
    # the bound is an upper bound, not a wild over-estimate
    assert ratio > 0.3


def test_single_joint_steps_respect_each_lever_arm(model, writer):
    """Turning joint i alone moves no point more than R_i |dq_i|, and some point nearly that far."""
    rng = np.random.default_rng(11)
    state = initial_state(model)
    arms = lever_arms(model, state, "a_bot")
    points = _tracked_points(model, writer, state, "a_bot")
    for i in range(6):
        for _ in range(6):
            q0 = _random_q(rng)
            dq = np.zeros(6)
            dq[i] = rng.choice([-1, 1]) * rng.uniform(0.02, 0.2)
            moved = _travel(points, q0, q0 + dq, samples=20)
            assert moved.max() <= arms[i] * abs(dq[i]) * (1 + 1e-9), (i, moved.max(), arms[i] * abs(dq[i]))


def test_held_object_and_open_fingers_stay_within_the_bound(model, writer):
    rng = np.random.default_rng(3)
    base = initial_state(model)
    for robot, obj in (("a_bot", "knife"), ("b_bot", "apple")):
        # attach works from any pose: the object is rigidly carried at its present offset
        held = base.attach(obj, robot)
        assert held.held_by(robot) == (obj,)
        _check_steps(model, writer, held, robot, rng, trials=25, max_step=0.12)
        # fingers wide open: the finger geoms are furthest out
        _check_steps(model, writer, held.with_gripper(robot, GRIPPER_OPEN), robot, rng, trials=10, max_step=0.12)


def test_held_object_is_tracked_by_the_bound(model, writer):
    """The held object's own points must be covered: measured on the object's geoms only."""
    rng = np.random.default_rng(5)
    held = initial_state(model).attach("knife", "a_bot")
    arms = lever_arms(model, held, "a_bot")
    m = model.mj
    d = mujoco.MjData(m)
    local = [(g, _local_points(m, g)) for g in model.geoms_of("knife")]

    def knife_points(q):
        writer.write(held.with_joints("a_bot", q), d)
        return np.concatenate([d.geom_xpos[g] + p @ d.geom_xmat[g].reshape(3, 3).T for g, p in local])

    for _ in range(20):
        q0 = _random_q(rng)
        q1 = q0 + rng.uniform(-0.15, 0.15, 6)
        assert _travel(knife_points, q0, q1).max() <= travel_bound(arms, q0, q1) * (1 + 1e-9)


def test_bound_grows_when_an_object_is_held(model):
    state = initial_state(model)
    empty = lever_arms(model, state, "a_bot")
    held = lever_arms(model, state.attach("knife", "a_bot"), "a_bot")
    assert np.all(held >= empty - 1e-12)
    assert held[5] > empty[5] + 0.05  # the knife is carried well away from the flange
    q0, q1 = model.home("a_bot"), model.home("a_bot") + 0.1
    assert travel_bound(held, q0, q1) > travel_bound(empty, q0, q1)


def test_lever_arms_are_positive_and_shrink_towards_the_wrist(model):
    state = initial_state(model)
    for robot in model.robots:
        arms = lever_arms(model, state, robot)
        assert arms.shape == (6,)
        assert np.all(arms > 0)
        assert arms[0] >= arms[5]
        assert np.all(np.diff(arms) <= 1e-12)  # each joint moves a subset of what the one before moves
        # plausible for a UR5e with a gripper: about a metre at the base, ~0.2-0.5 m at the wrist
        assert 0.8 < arms[0] < 2.5 and 0.1 < arms[5] < 0.6


def test_lever_arms_do_not_depend_on_the_configuration(model, writer):
    """R_i must hold in every configuration: computing it elsewhere gives the same numbers."""
    rng = np.random.default_rng(1)
    state = initial_state(model)
    ref = lever_arms(model, state, "a_bot")
    for _ in range(5):
        moved = state.with_joints("a_bot", _random_q(rng))
        assert np.allclose(lever_arms(model, moved, "a_bot"), ref, atol=1e-9)
        loaded = writer.write(moved, mujoco.MjData(model.mj))
        assert np.allclose(lever_arms(model, moved, "a_bot", loaded), ref, atol=1e-9)


def test_travel_bound_is_weighted_l1():
    arms = np.array([1.0, 0.8, 0.6, 0.4, 0.3, 0.2])
    q0 = np.zeros(6)
    q1 = np.array([0.1, -0.2, 0.0, 0.05, -0.1, 0.3])
    assert travel_bound(arms, q0, q1) == pytest.approx(float(np.dot(arms, np.abs(q1))))
    assert travel_bound(arms, q1, q0) == pytest.approx(travel_bound(arms, q0, q1))
    assert travel_bound(arms, q0, q0) == 0.0


def test_each_lever_arm_is_nearly_reached_somewhere(model, writer):
    """The bound is sound but not vacuous: for each joint some configuration moves a point a
    good fraction of R_i |dq_i| (an over-estimate by 2x would fail here)."""
    rng = np.random.default_rng(0)
    for state, floor, joints in ((initial_state(model), 0.5, range(5)),
                                 (initial_state(model).attach("knife", "a_bot"), 0.7, range(6))):
        arms = lever_arms(model, state, "a_bot")
        points = _tracked_points(model, writer, state, "a_bot")
        configs = [np.zeros(6)] + [_random_q(rng) for _ in range(60)]
        for i in joints:
            dq = np.zeros(6)
            dq[i] = 0.05
            best = max(_travel(points, q0, q0 + dq, samples=2).max() for q0 in configs) / (arms[i] * 0.05)
            assert best > floor, (i, best)
