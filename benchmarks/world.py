"""Benchmarks of the world layer: collision query, IK, rendering. Prints medians.

Run: python benchmarks/world.py [--full]. Targets: dual-arm collision query <= 50 us median.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time

import numpy as np
from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.world.collision import CollisionChecker
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.pose import from_xyz_yaw, rot_x
from vilain_tamp.world.scene.examples import resolve_scene
from vilain_tamp.world.state import initial_state


def _median_us(fn, arguments, repeat: int) -> float:
    """Median wall time of fn(arg) over `repeat` calls cycling through `arguments`, in microseconds."""
    times = []
    n = len(arguments)
    for i in range(repeat):
        arg = arguments[i % n]
        start = time.perf_counter()
        fn(arg)
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e6


TARGET_QUERY_US = 50.0  # the dual-arm collision query (docstring above)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_mode(parser, "more repetitions (5000 queries, 15 renders)")
    args = parser.parse_args(argv)
    print(f"environment: {current_environment().describe()}")
    repeat = 5000 if args.full else 500

    scene = resolve_scene("slice_serve_cucumber")
    model = build_model(scene)
    state = initial_state(model)
    checker = CollisionChecker(model)
    rng = np.random.default_rng(0)

    # collision queries: both arms near home (mostly free, the common case while planning)
    states = []
    for _ in range(200):
        s = state
        for robot in model.robots:
            s = s.with_joints(robot, model.home(robot) + rng.normal(0.0, 0.15, 6))
        states.append(s)
    checker.is_collision_free(states[0])
    free_us = _median_us(checker.is_collision_free, states, repeat)

    # ... and with the cucumber held by a_bot (the second kinematics pass)
    q_grasp = model.kinematics("a_bot").ik(
        from_xyz_yaw(state.object_pose("cucumber")[:3, 3], 0.0) @ rot_x(math.pi), model.home("a_bot")
    )[0]
    held = state.with_joints("a_bot", q_grasp).with_gripper("a_bot", 0.045).attach("cucumber", "a_bot")
    held_states = [held.with_joints("a_bot", q_grasp + rng.normal(0.0, 0.05, 6)) for _ in range(200)]
    held_us = _median_us(checker.is_collision_free, held_states, repeat)
    named_us = _median_us(checker.collisions, states, max(200, repeat // 10))

    # IK: random reachable poses for a_bot
    kin = model.kinematics("a_bot")
    poses = [kin.fk(rng.uniform(-math.pi, math.pi, 6)) for _ in range(200)]
    ik_us = _median_us(kin.ik, poses, max(500, repeat // 5))
    fk_us = _median_us(kin.fk, [rng.uniform(-math.pi, math.pi, 6) for _ in range(200)], repeat)

    measures = [
        Measure("collision query, dual arm (is_collision_free)", free_us, TARGET_QUERY_US, "us"),
        Measure("collision query, object held", held_us, None, "us"),
        Measure("named collision pairs (collisions)", named_us, None, "us"),
        Measure("UR5e IK, all solutions", ik_us, None, "us"),
        Measure("UR5e FK (TCP)", fk_us, None, "us"),
    ]

    try:
        from vilain_tamp.world.camera import Camera, RenderingUnavailable

        camera = Camera(model, (1280, 720))
        camera.render(state)
        renders = 15 if args.full else 5
        render_ms = _median_us(camera.render, [state], renders) / 1000.0
        measures.append(Measure("render 1280x720 (rgb + depth + segmentation)", render_ms, None, "ms"))
    except RenderingUnavailable as error:
        print(f"render: skipped ({error})")
    print_measures(measures)
    return 0


if __name__ == "__main__":
    sys.exit(main())
