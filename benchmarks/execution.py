"""Benchmarks of execution in physics: simulated seconds per wall second, the cost of a look. Medians.

Run: python benchmarks/execution.py [--full]. Executes the verified plan of pick_and_place/01
(pick the apple, place it on the plate) in MuJoCo physics, and separately times the camera
observation (render depth + segmentation, fit every object's pose) and its parts. Then executes
slice_and_serve/01 from its stored trajectories document (as `eval --execute` does) with the
slices pushed 4 cm, open loop and adaptive: wall seconds per execution and per replan.
"""

from __future__ import annotations

import argparse
import statistics
import time

from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.execution.disturb import Disturbances
from vilain_tamp.execution.executor import ExecutionSettings, Executor
from vilain_tamp.execution.simulator import Simulator
from vilain_tamp.pipeline.solution import read_solution, solution_document
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, solve


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_mode(parser, "more repetitions (5 executions, 20 looks)")
    args = parser.parse_args(argv)
    print(f"environment: {current_environment().describe()}")
    runs = 5 if args.full else 2
    looks = 20 if args.full else 5

    problem = load_problem("pick_and_place", 1)
    scene, truth = problem.scene(), problem.ground_truth()
    cache = KitchenCache()
    result = solve(load_domain(), truth, scene, TampBudget(seed=0), cache=cache)
    assert result.success
    executor = Executor(scene, cache=cache)

    ratios, physics_ratios, walls = [], [], []
    for run in range(runs):
        record = executor.run(result.plan, result.trajectories, truth.goal, ExecutionSettings(seed=run))
        assert record.success, record.failures
        walls.append(record.wall_time_s)
        ratios.append(record.sim_time_s / record.wall_time_s)
        physics_ratios.append(record.sim_time_s / record.time["physics_s"])
    print(f"execute pick_and_place/01 ({record.sim_time_s:.1f} simulated s, {len(record.observations)} looks): "
          f"{statistics.median(walls):.2f} s wall")
    print(f"  simulated s per wall s, whole execution (physics + camera): {statistics.median(ratios):.1f}")
    print(f"  simulated s per wall s, physics alone (stepping, control, contacts): {statistics.median(physics_ratios):.1f}")

    sim = Simulator(executor.physics)
    sim.reset({item.name: item.pose.matrix() for item in scene.items})
    sim.run_for(0.5)
    beliefs = {item.name: item.pose.matrix() for item in scene.items}
    perception = executor.perception
    perception.observe(sim, "warm-up", beliefs)
    costs, renders = [], []
    for _ in range(looks):
        costs.append(perception.observe(sim, "look", beliefs).wall_s)
        began = time.perf_counter()
        perception.camera.render(sim.d)
        renders.append(time.perf_counter() - began)
    w, h = perception.camera.width, perception.camera.height
    print(f"one observation ({w}x{h}, {len(scene.items)} objects fitted): {1000 * statistics.median(costs):.1f} ms "
          f"(render {1000 * statistics.median(renders):.1f} ms, pose fitting the rest)")
    steps = 2000
    began = time.perf_counter()
    sim.step(steps)
    per_step = (time.perf_counter() - began) / steps
    print(f"one physics step ({1000 * sim.dt:.0f} ms simulated, arms holding still): {1e6 * per_step:.0f} us")
    serve_walls = _slice_and_serve(runs)
    print_measures([  # no issue has set a target for execution yet
        Measure("execute pick_and_place/01, wall", statistics.median(walls), None),
        Measure("one observation", statistics.median(costs), None),
        *(Measure(f"execute slice_and_serve/01, {mode}, wall", wall, None) for mode, wall in serve_walls.items()),
    ])
    return 0


def _slice_and_serve(runs: int) -> dict[str, float]:
    """slice_and_serve/01 from its stored trajectories, slices pushed 4 cm: both execution modes.

    Returns the median wall seconds per mode.
    """
    medians: dict[str, float] = {}
    problem = load_problem("slice_and_serve", 1)
    scene, truth = problem.scene(), problem.ground_truth()
    cache = KitchenCache()
    result = solve(load_domain(), truth, scene, TampBudget(seed=0), cache=cache)
    assert result.success
    stored = read_solution(solution_document(result.plan, result.trajectories, cache.world(scene).model))
    executor = Executor(scene, cache=cache)
    for adaptive in (False, True):
        walls, replans, successes = [], [], 0
        for run in range(runs):
            settings = ExecutionSettings(adaptive=adaptive, seed=run, disturb=Disturbances(slice_shift=0.04))
            record = executor.run(stored.plan, stored.segments, truth.goal, settings)
            walls.append(record.wall_time_s)
            replans += [r.wall_s for r in record.replans]
            successes += record.success
        replan = f", {len(replans)} replans of {1000 * statistics.median(replans):.0f} ms median" if replans else ""
        print(f"execute slice_and_serve/01 from stored trajectories, slices pushed 4 cm, "
              f"{'adaptive' if adaptive else 'open loop'}: {statistics.median(walls):.2f} s wall, "
              f"{successes}/{runs} succeed{replan}")
        medians["adaptive" if adaptive else "open loop"] = statistics.median(walls)
    return medians


if __name__ == "__main__":
    raise SystemExit(main())
