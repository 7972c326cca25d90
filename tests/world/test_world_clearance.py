"""The clearance query: the plain checker's verdict, and a distance that never overstates.

Why: path checks skip every configuration within the clearance of a checked one
(motion/planners.py `first_blocked`); a clearance larger than the true distance to something the
arm may not touch would let a collision through unseen. The references here are independent of
the inflated model: a full write into a fresh MjData with `mj_forward` for the verdict, and
MuJoCo's `mj_geomDistance` on the unmodified model for the distances.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.world.clearance import LINK_MARGINS, SLACK, STILL, body_links
from vilain_tamp.world.collision import AllowedCollisionMatrix, CollisionChecker
from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.model import build_model
from vilain_tamp.world.pose import from_xyz_yaw, rot_x
from vilain_tamp.world.scene import resolve_scene
from vilain_tamp.world.state import WorldState, initial_state
from vilain_tamp.world.sweep import lever_arms_by_link


@pytest.fixture(scope="module")
def kitchen():
    model = build_model(resolve_scene("slice_serve_cucumber"))
    return model, initial_state(model)


def _bases(model, state: WorldState) -> list[WorldState]:
    """Free arms; the cucumber held by a_bot; the same with b_bot moved."""
    q = model.kinematics("a_bot").ik(from_xyz_yaw(state.object_pose("cucumber")[:3, 3], 0.0) @ rot_x(math.pi),
                                     model.home("a_bot"))[0]
    held = state.with_joints("a_bot", q).with_gripper("a_bot", 0.045).attach("cucumber", "a_bot")
    return [state, held, held.with_joints("b_bot", model.home("b_bot") + 0.3)]


def _free(model, state: WorldState) -> bool:
    data = mujoco.MjData(model.mj)
    StateWriter(model).write(state, data)
    mujoco.mj_forward(model.mj, data)
    mask = AllowedCollisionMatrix.for_state(state).mask(model)
    for i in range(data.ncon):
        contact = data.contact[i]
        b1, b2 = (int(model.geom_body[g]) for g in contact.geom)
        if contact.dist < -1e-5 and not mask[b1, b2]:
            return False
    return True


def _never_collide(m: mujoco.MjModel, b1: int, b2: int) -> bool:
    """Pairs MuJoCo filters out before any collider runs (the same welded body, or welded bodies
    that are parent and child), so neither the plain checker nor the clearance ever sees them."""
    w1, w2 = int(m.body_weldid[b1]), int(m.body_weldid[b2])
    return w1 == w2 or (w2 != 0 and int(m.body_parentid[w1]) == w2) or (w1 != 0 and int(m.body_parentid[w2]) == w1)


def _true_clearance(model, state: WorldState, robot: str) -> np.ndarray:
    """Per link (the joint turning the deeper body of a pair last), the smallest distance between
    a geom `robot` moves and one it may not touch, capped at the margin, from mj_geomDistance on
    the unmodified model."""
    data = mujoco.MjData(model.mj)
    StateWriter(model).write(state, data)
    mask = AllowedCollisionMatrix.for_state(state).mask(model)
    links = body_links(model, state, robot)
    m = model.mj
    solid = [g for g in range(m.ngeom) if m.geom_contype[g] or m.geom_conaffinity[g]]
    best = np.array(LINK_MARGINS, float)
    for g1 in solid:
        b1 = int(model.geom_body[g1])
        if links[b1] == STILL:
            continue
        for g2 in solid:
            b2 = int(model.geom_body[g2])
            if b1 == b2 or mask[b1, b2] or (links[b2] != STILL and g2 < g1) or _never_collide(m, b1, b2):
                continue
            row = max(links[b1], links[b2])
            best[row] = min(best[row], float(mujoco.mj_geomDistance(m, data, g1, g2, max(LINK_MARGINS), None)))
    return best


def test_clearance_gives_the_plain_verdict_and_never_overstates(kitchen) -> None:
    model, state = kitchen
    checker = CollisionChecker(model)
    rng = np.random.default_rng(11)
    seen = {"collision": 0, "near": 0, "far": 0}
    for base in _bases(model, state):
        for robot in model.robots:
            clearance = checker.arm_clearance(base, robot)
            for k in range(25):
                spread = (0.15, 0.6, 1.5)[k % 3]
                q = base.joint_values(robot) + rng.normal(0.0, spread, 6)
                moved = base.with_joints(robot, q)
                c = clearance(q)
                assert (c.min() >= 0) == _free(model, moved), (robot, q, c)
                if c.min() < 0:
                    assert (c < 0).all()
                    seen["collision"] += 1
                    continue
                assert (c <= _true_clearance(model, moved, robot) + 1e-9).all(), (robot, q, c)
                seen["far" if (c >= np.array(LINK_MARGINS) - SLACK - 1e-12).all() else "near"] += 1
    assert all(seen.values()), seen  # every kind of answer was exercised


def test_every_configuration_within_the_clearance_is_free(kitchen) -> None:
    """The property the path checks rely on, asked directly: step from q by exactly the travel
    the clearance allows, in random joint directions, and find no collision on the way."""
    model, state = kitchen
    checker = CollisionChecker(model)
    rng = np.random.default_rng(5)
    stepped = 0
    for base in _bases(model, state):
        for robot in model.robots:
            rows = lever_arms_by_link(model, base, robot)
            clearance = checker.arm_clearance(base, robot)
            for _ in range(30):
                q = base.joint_values(robot) + rng.normal(0.0, 0.5, 6)
                c = clearance(q)
                if c.min() <= 0:
                    continue
                direction = rng.normal(0.0, 1.0, 6)
                far = q + direction * float(np.min(c / (rows @ np.abs(direction))))  # the longest step every link allows
                for t in np.linspace(0.0, 1.0, 9):
                    assert _free(model, base.with_joints(robot, q + t * (far - q))), (robot, q, c, t)
                stepped += 1
    assert stepped > 30


def test_clearance_leaves_the_model_and_other_queries_alone(kitchen) -> None:
    model, state = kitchen
    margins, types, affinities = model.mj.geom_margin.copy(), model.mj.geom_contype.copy(), model.mj.geom_conaffinity.copy()
    checker = CollisionChecker(model)
    held = _bases(model, state)[1]
    clearance_a = checker.arm_clearance(held, "a_bot")
    clearance_b = checker.arm_clearance(state, "b_bot")
    validity = checker.arm_validity(held, "b_bot")
    rng = np.random.default_rng(3)
    for _ in range(20):
        qa = held.joint_values("a_bot") + rng.normal(0.0, 0.6, 6)
        qb = state.joint_values("b_bot") + rng.normal(0.0, 0.6, 6)
        assert (clearance_a(qa).min() >= 0) == _free(model, held.with_joints("a_bot", qa))
        assert (clearance_b(qb).min() >= 0) == _free(model, state.with_joints("b_bot", qb))
        assert validity(qb) == _free(model, held.with_joints("b_bot", qb))
        assert checker.is_collision_free(held.with_joints("a_bot", qa)) == _free(model, held.with_joints("a_bot", qa))
    assert np.array_equal(model.mj.geom_margin, margins)
    assert np.array_equal(model.mj.geom_contype, types) and np.array_equal(model.mj.geom_conaffinity, affinities)


def test_a_state_whose_still_bodies_collide_is_in_collision_everywhere(kitchen) -> None:
    """Two objects pushed into each other: no arm motion can free them."""
    model, state = kitchen
    names = [n for n in model.objects if state.support_of(n) is not None]
    a, b = names[0], names[1]
    pose = state.object_pose(b)
    inside = state.with_object_pose(a, pose)
    checker = CollisionChecker(model)
    assert not _free(model, inside)
    for robot in model.robots:
        assert (checker.arm_clearance(inside, robot)(inside.joint_values(robot)) < 0).all()
        assert not checker.arm_validity(inside, robot)(inside.joint_values(robot))
