"""Planning speed against issue 16's targets: collision query inside planning, TAMP per problem,
Slice and Serve. Prints measured medians beside the targets.

Why a separate benchmark: benchmarks/world.py times the collision checker on its own, which hides
what a query costs inside a search (building states, writing the world into MuJoCo). Here every
query the planner and the dense replay make is timed (validity: "is q free?", as OMPL asks;
clearance: "is q free, and how far may the arm move from it?", with which every other path check
skips configurations it knows are free, world/clearance.py) while the benchmark's
ground-truth plans are realised (motion level only: Fast Downward runs once per problem, outside
the timings, since its ~0.3 s start-up is not motion planning).

Run: MUJOCO_GL=egl .venv/bin/python benchmarks/planning_speed.py [--repeat N] [--full] [--task T]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections import defaultdict
from typing import Callable

import numpy as np
from bench_mode import add_mode  # benchmarks/bench_mode.py

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.planner import plan
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan

TARGET_QUERY_US = 25.0
TARGET_PROBLEM_S = 0.1
TARGET_SLICE_SERVE_S = 0.25

#: wall time of every query, by kind: "validity" (q -> free?) and "clearance" (q -> how far free)
_QUERY_TIMES: dict[str, list[float]] = {"validity": [], "clearance": []}


def _timed(original: Callable, kind: str) -> Callable:
    """Wrap a MotionWorld query factory (validity or clearance) so each query's wall time is recorded."""
    def factory(self: MotionWorld, state, robot: str) -> Callable[[np.ndarray], object]:
        inner = original(self, state, robot)
        clock = time.perf_counter
        record = _QUERY_TIMES[kind].append

        def query(q: np.ndarray) -> object:
            began = clock()
            answer = inner(q)
            record(clock() - began)
            return answer

        return query

    return factory


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="realisations per problem (median taken)")
    add_mode(parser, "every problem (default: every third problem plus slice_and_serve/01..03)")
    parser.add_argument("--task", default=None, help="only this task")
    args = parser.parse_args(argv)
    print(f"environment: {current_environment().describe()}")
    MotionWorld.validity = _timed(MotionWorld.validity, "validity")  # type: ignore[method-assign]  # counted, for this run
    MotionWorld.clearance = _timed(MotionWorld.clearance, "clearance")  # type: ignore[method-assign]  # counted, for this run
    domain = load_domain()
    problems = [p for p in list_problems(args.task) if not p.infeasible]
    if not args.full:
        problems = [p for i, p in enumerate(problems) if i % 3 == 0 or p.id in
                    ("slice_and_serve/01", "slice_and_serve/02", "slice_and_serve/03")]
    per_problem: dict[str, float] = {}
    per_task: dict[str, list[float]] = defaultdict(list)
    began = time.perf_counter()
    for problem in problems:
        scene = problem.scene()
        steps = plan(domain, problem.ground_truth(domain)).steps
        cache = KitchenCache()
        realise_plan(steps, scene, TampBudget(seed=0), cache=cache)  # compile the model outside the timings
        times = []
        for _ in range(args.repeat):
            result = realise_plan(steps, scene, TampBudget(seed=0), cache=cache)
            times.append(result.stats.motion_planning_s)
        per_problem[problem.id] = statistics.median(times)
        per_task[problem.task].append(per_problem[problem.id])
        print(f"  {problem.id:24s} {per_problem[problem.id]:7.3f} s  success={result.success}", flush=True)
    every = _QUERY_TIMES["validity"] + _QUERY_TIMES["clearance"]
    query_us = 1e6 * statistics.median(every) if every else float("nan")
    problem_s = statistics.median(per_problem.values())
    serve = per_task.get("slice_and_serve", [])
    serve_s = statistics.median(serve) if serve else float("nan")
    print(f"\n{'measure':44s} {'median':>10s} {'target':>10s}")
    print(f"{'collision query inside planning':44s} {query_us:8.1f}us {TARGET_QUERY_US:8.1f}us  (n={len(every)})")
    for kind, times in _QUERY_TIMES.items():
        if times:
            print(f"  {kind + ' queries':42s} {1e6 * statistics.median(times):8.1f}us  "
                  f"(n={len(times)}, {len(times) / max(1, len(problems) * (args.repeat + 1)):.0f} per solve)")
    print(f"{'TAMP motion level per problem':44s} {problem_s:9.3f}s {TARGET_PROBLEM_S:9.3f}s  (n={len(per_problem)})")
    print(f"{'Slice and Serve per problem':44s} {serve_s:9.3f}s {TARGET_SLICE_SERVE_S:9.3f}s  (n={len(serve)})")
    for task, times in per_task.items():
        print(f"  {task:42s} {statistics.median(times):9.3f}s")
    print(f"wall time {time.perf_counter() - began:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
