"""Poses read through the physics camera: the estimator renders the simulation's own MjData
(PhysicsCamera) and fits each object's known shape to its depth pixels; the reading records what
it saw, where, and how far that is from the simulated truth."""

from __future__ import annotations

import mujoco
import numpy as np

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.execution.physics_model import build_physics_model
from vilain_tamp.execution.simulator import Simulator
from vilain_tamp.perception.pose_reading import PoseEstimator


def test_the_physics_camera_sees_every_object_where_the_simulation_has_it():
    """At rest, every object seen is fitted within a centimetre of its simulated pose."""
    physics = build_physics_model(load_problem("pick_and_place", 1).scene())
    sim = Simulator(physics)
    mujoco.mj_forward(sim.m, sim.d)
    reading = PoseEstimator(physics).observe(sim, "start", {})
    assert {"apple"} <= set(reading.estimates)
    for name, estimate in reading.estimates.items():
        body = mujoco.mj_name2id(sim.m, mujoco.mjtObj.mjOBJ_BODY, name)
        assert np.linalg.norm(np.asarray(estimate.xyz)[:2] - sim.d.xpos[body][:2]) < 0.01, name
        assert estimate.error_m < 0.02
    written = reading.to_dict()
    assert written["label"] == "start" and {e["name"] for e in written["estimates"]} == set(reading.estimates)
    assert set(written["unseen"]) | set(reading.estimates) <= sim.present()
