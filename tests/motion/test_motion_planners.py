"""Resolutions of the path planners (motion/planners.py) and of the motion world (world_view.py)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vilain_tamp.motion.planners import (
    CHECK_RESOLUTION,
    first_blocked_step,
    first_invalid,
    interpolate,
    joint_resolution,
    shortcut,
)
from vilain_tamp.motion.world_view import MAX_TRAVEL, MotionWorld
from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.pose import from_xyz_yaw, rot_x
from vilain_tamp.world.sweep import lever_arms, travel_bound

DOWN = rot_x(math.pi)


def band(lo=0.4995, hi=0.5005):
    """Valid unless joint 0 lies strictly inside the thin band (lo, hi)."""
    return lambda q: not (lo < q[0] < hi)


# ====================================================================== plain callables
def test_joint_resolution_caps_every_joint_step():
    rng = np.random.default_rng(0)
    for _ in range(50):
        q0, q1 = rng.uniform(-3, 3, 6), rng.uniform(-3, 3, 6)
        path = interpolate(q0, q1, joint_resolution(0.1))
        assert np.array_equal(path[0], q0) and np.allclose(path[-1], q1)
        steps = np.abs(np.diff(np.array(path), axis=0))
        assert steps.max() <= 0.1 + 1e-12
        assert len(path) - 1 == math.ceil(np.max(np.abs(q1 - q0)) / 0.1 - 1e-9)  # no more than needed
        assert np.allclose(np.diff(np.array(path), axis=0), (q1 - q0) / (len(path) - 1))  # equal sub-steps


def test_float_resolution_is_a_joint_resolution():
    q0, q1 = np.zeros(6), np.array([0.5, -0.2, 0.1, 0.0, 0.0, 0.05])
    assert len(interpolate(q0, q1, 0.05)) == len(interpolate(q0, q1, joint_resolution(0.05))) == 11
    assert len(interpolate(q0, q1)) == math.ceil(0.5 / CHECK_RESOLUTION) + 1
    assert len(interpolate(q0, q0, 0.05)) == 2  # a zero step still gives both ends
    assert len(interpolate(q0, q1, lambda a, b: 7)) == 8  # callable resolutions are taken at their word


def test_first_invalid_finds_a_thin_band_that_coarse_checks_miss():
    path = [np.zeros(6), np.array([0.9, 0, 0, 0, 0, 0])]
    is_valid = band()
    assert first_invalid(path, is_valid, 0.03) is None  # samples at 0.48 and 0.51 jump over it
    hit = first_invalid(path, is_valid, 0.0005)
    assert hit is not None and 0.4995 < hit[0] < 0.5005
    # the same through a callable resolution
    hit = first_invalid(path, is_valid, lambda a, b: int(np.ceil(np.max(np.abs(b - a)) / 0.0004)))
    assert hit is not None and 0.4995 < hit[0] < 0.5005


def test_first_invalid_returns_the_first_hit_along_a_multi_waypoint_path():
    path = [np.zeros(6), np.array([0.3, 0, 0, 0, 0, 0]), np.array([1.0, 0, 0, 0, 0, 0]), np.array([0.2, 0, 0, 0, 0, 0])]
    is_valid = lambda q: not (0.4995 < q[0] < 0.5005 or 0.8995 < q[0] < 0.9005)  # noqa: E731
    hit = first_invalid(path, is_valid, 0.0002)
    assert hit is not None and 0.4995 < hit[0] < 0.5005
    assert first_invalid([np.full(6, 0.5)] + path, is_valid, 0.0002)[0] == 0.5  # an invalid start is reported
    assert first_invalid(path[:2], is_valid, 0.0002) is None


def test_shortcut_keeps_paths_valid_at_the_given_resolution():
    rng = np.random.default_rng(4)
    # a detour around the band: valid at a fine resolution, but a straight shortcut would cross it
    is_valid = lambda q: not (0.4995 < q[0] < 0.5005 and abs(q[1]) < 0.3)  # noqa: E731
    path = [np.zeros(6), np.array([0.0, 0.5, 0, 0, 0, 0]), np.array([0.9, 0.5, 0, 0, 0, 0]), np.array([0.9, 0, 0, 0, 0, 0])]
    assert first_invalid(path, is_valid, 0.0002) is None
    short = shortcut(path, is_valid, rng, rounds=40, resolution=0.0002)
    assert first_invalid(short, is_valid, 0.0002) is None and len(short) > 2
    assert np.array_equal(short[0], path[0]) and np.array_equal(short[-1], path[-1])
    coarse = shortcut(path, is_valid, np.random.default_rng(4), rounds=40, resolution=0.03)
    assert len(coarse) == 2  # what a coarse check lets through: the straight line over the band


# ====================================================================== the motion world's resolution


def test_resolution_keeps_every_sub_step_within_max_travel(world, start):
    rng = np.random.default_rng(2)
    held = start.attach("knife", "b_bot")
    for state, robot in ((start, "a_bot"), (held, "b_bot")):
        arms = lever_arms(world.model, state, robot)
        assert np.allclose(world.lever_arms(state, robot), arms)
        for max_travel in (None, 0.01, 0.002):
            limit = world.max_travel if max_travel is None else max_travel
            steps = world.resolution(state, robot, max_travel)
            for _ in range(20):
                q0 = rng.uniform(-math.pi, math.pi, 6)
                q1 = q0 + rng.uniform(-0.5, 0.5, 6)
                path = interpolate(q0, q1, steps)
                for a, b in zip(path, path[1:]):
                    assert travel_bound(arms, a, b) <= limit * (1 + 1e-9)
                # and no more sub-steps than the bound needs
                assert len(path) - 1 <= max(1, math.ceil(travel_bound(arms, q0, q1) / limit))


def test_resolution_sub_steps_move_no_geom_further_than_max_travel(world, start):
    """Measured in MuJoCo: between two checks no geom centre of the arm or its load moves > max_travel."""
    model = world.model
    held = start.attach("knife", "a_bot")
    geoms = [g for b in model.arm_links("a_bot")[1:] + model.gripper_links("a_bot") + ("knife",) for g in model.geoms_of(b)]
    d = mujoco.MjData(model.mj)
    writer = StateWriter(model)
    rng = np.random.default_rng(9)
    for _ in range(5):
        q0 = rng.uniform(-math.pi, math.pi, 6)
        path = interpolate(q0, q0 + rng.uniform(-0.3, 0.3, 6), world.resolution(held, "a_bot"))
        prev = None
        for q in path:
            writer.write(held.with_joints("a_bot", q), d)
            cur = np.array(d.geom_xpos[geoms])
            if prev is not None:
                assert np.linalg.norm(cur - prev, axis=1).max() <= MAX_TRAVEL
            prev = cur


def test_halving_max_travel_doubles_the_steps(world, start):
    q0 = world.home("a_bot")
    q1 = q0 + np.array([0.6, -0.3, 0.4, 0.2, -0.5, 0.8])
    coarse = world.resolution(start, "a_bot", 0.01)(q0, q1)
    fine = world.resolution(start, "a_bot", 0.005)(q0, q1)
    assert coarse > 50
    assert 2 * coarse - 1 <= fine <= 2 * coarse
    assert world.resolution(start, "a_bot")(q0, q1) == fine  # the default is 5 mm
    # holding something far out needs more checks for the same step
    assert world.resolution(start.attach("knife", "a_bot"), "a_bot", 0.005)(q0, q1) > fine
    assert world.resolution(start, "a_bot")(q0, q0) == 1


def test_max_travel_must_be_positive(world):
    with pytest.raises(ValueError):
        MotionWorld(world.model, max_travel=0.0)


def test_first_collision_finds_the_table_between_free_ends(world, start):
    model = world.model
    kin = model.kinematics("a_bot")
    home = model.home("a_bot")
    down = kin.ik(from_xyz_yaw((0.0, -0.15, 0.70), 0.0) @ DOWN, home)[0]  # gripper in the table
    assert not world.is_free(start.with_joints("a_bot", down))
    assert world.first_collision(start, "a_bot", [home]) is None
    hit = world.first_collision(start, "a_bot", [home, down])
    assert hit is not None
    q, pairs = hit.q, hit.pairs
    assert pairs and any("table" in pair or "cutting_board" in pair or "tray" in pair for pair in pairs)
    assert not world.is_free(start.with_joints("a_bot", q))
    # the reported configuration is the first bad one: the one before it (one resolution step back) is free
    steps = world.resolution(start, "a_bot")
    path = interpolate(home, down, steps)
    k = next(i for i, p in enumerate(path) if np.allclose(p, q))
    assert k > 0 and world.is_free(start.with_joints("a_bot", path[k - 1]))
    # a free path
    up = kin.ik(from_xyz_yaw((0.1, -0.2, 1.1), 0.0) @ DOWN, home)[0]
    assert world.first_collision(start, "a_bot", [home, up]) is None


# ------------------------------------------------------------------ walking a path by clearance
_DISCS = np.array([[0.5, 0.5, 0.2], [0.2, 0.8, 0.1], [0.8, 0.2, 0.15]])  # x, y, radius


def _disc_clearance(q: np.ndarray) -> np.ndarray:
    """A point in the plane among discs: its distance to the nearest (negative inside), per entry
    two readings (the same distance, and half of it: a part that may move only half as far)."""
    gap = float(np.min(np.hypot(_DISCS[:, 0] - q[0], _DISCS[:, 1] - q[1]) - _DISCS[:, 2]))
    return np.array([gap, gap / 2]) if gap >= 0 else np.array([-1.0, -1.0])


def _disc_travel(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    step = float(np.hypot(*(np.asarray(b) - np.asarray(a))))
    return np.array([step, step / 2])


def test_first_blocked_returns_what_checking_every_configuration_returns() -> None:
    """On random polylines among discs, the clearance walk finds the same first invalid
    configuration (or none) as `first_invalid`, with fewer queries."""
    rng = np.random.default_rng(4)
    queries = {"all": 0, "walk": 0}

    def counted(kind, fn):
        def inner(q):
            queries[kind] += 1
            return fn(q)
        return inner

    blocked = 0
    for _ in range(300):
        path = [rng.uniform(0.0, 1.0, 2) for _ in range(rng.integers(1, 5))]
        valid = counted("all", lambda q: _disc_clearance(q)[0] >= 0)
        expected = first_invalid(path, valid, 0.004)
        found = first_blocked_step(path, counted("walk", _disc_clearance), 0.004, _disc_travel)
        if expected is None:
            assert found is None
            continue
        blocked += 1
        step, q = found
        assert np.array_equal(q, expected)
        # the step it lies on: the first waypoint, or the segment whose interpolation holds it
        if step == 0:
            assert np.array_equal(q, path[0])
        else:
            assert any(np.array_equal(q, p) for p in interpolate(path[step - 1], path[step], 0.004))
    assert 30 < blocked < 300 and queries["walk"] < queries["all"] / 3


def test_each_link_row_bounds_how_far_that_links_points_move(world, start):
    """world/sweep.py lever_arms_by_link: a point at the rim of any geom the arm moves (a link, a
    finger, the held knife) travels at most its link's row . |dq| on a straight joint step, and
    points of two links close in by at most the deeper one's row (the clearance walk relies on it)."""
    from vilain_tamp.world.clearance import body_links
    from vilain_tamp.world.sweep import lever_arms_by_link

    model = world.model
    held = start.attach("knife", "a_bot")
    rows = lever_arms_by_link(model, held, "a_bot")
    links = body_links(model, held, "a_bot")
    geoms = [g for g in range(model.mj.ngeom) if links[model.geom_body[g]] >= 0 and
             (model.mj.geom_contype[g] or model.mj.geom_conaffinity[g])]
    d = mujoco.MjData(model.mj)
    writer = StateWriter(model)
    rng = np.random.default_rng(21)

    def rim_points(q, directions):
        writer.write(held.with_joints("a_bot", q), d)
        return np.array([d.geom_xpos[g] + d.geom_xmat[g].reshape(3, 3) @ u * model.mj.geom_rbound[g]
                         for g, u in zip(geoms, directions)])

    for _ in range(20):
        q0 = rng.uniform(-math.pi, math.pi, 6)
        q1 = q0 + rng.uniform(-0.1, 0.1, 6)
        directions = rng.normal(size=(len(geoms), 3))
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
        moved = np.linalg.norm(rim_points(q1, directions) - rim_points(q0, directions), axis=1)
        bound = np.array([rows[links[model.geom_body[g]]] @ np.abs(q1 - q0) for g in geoms])
        assert (moved <= bound + 1e-9).all()


def test_first_collision_by_clearance_matches_checking_every_configuration(world, start):
    """On random multi-waypoint paths (repeated waypoints among them) of either arm, free or
    holding the knife, MotionWorld.first_collision finds the configuration and step that
    checking every configuration with the plain checker finds, in fewer queries."""
    rng = np.random.default_rng(13)
    queries = {"plain": 0, "walk": 0}
    blocked = 0
    for base in (start, start.attach("knife", "a_bot"), start.attach("knife", "b_bot")):
        for robot in world.model.robots:
            valid = world.validity(base, robot)

            def plain(q, valid=valid):
                queries["plain"] += 1
                return valid(q)

            for _ in range(25):
                path = [base.joint_values(robot) + rng.normal(0.0, 0.3, 6)]
                for _ in range(rng.integers(0, 4)):
                    path.append(path[-1].copy() if rng.random() < 0.2 else path[-1] + rng.normal(0.0, 0.4, 6))
                expected = first_invalid(path, plain, world.resolution(base, robot))
                clearance = world.clearance(base, robot)

                def walk(q, clearance=clearance):
                    queries["walk"] += 1
                    return clearance(q)

                found = first_blocked_step(path, walk, world.resolution(base, robot), world.travel(base, robot))
                hit = world.first_collision(base, robot, path)
                if expected is None:
                    assert found is None and hit is None
                    continue
                blocked += 1
                assert found is not None and np.array_equal(found[1], expected) and np.array_equal(hit.q, expected)
                assert hit.step == found[0] and hit.pairs
    assert blocked > 20 and queries["walk"] < queries["plain"] / 2
