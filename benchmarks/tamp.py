"""Median motion-planning time per action kind and per whole plan, on the benchmark's ground truth.

Targets (issue 4): median <= 50 ms per action, <= 1 s for a slice-and-serve plan, on 2 cores;
(issue 30) the median per feasible problem <= 0.1 s, for Slice and Serve <= 0.3 s.
Whole-plan times include the dense re-validation of the finished solution, shown on its own too.
`--max-travel` sets the validation resolution (default 5 mm; 0.03 is about as coarse as the former
0.03 rad joint step), to show what the denser checks cost.
By default one realisation per problem; --full: three (median taken).
Run: .venv/bin/python benchmarks/tamp.py [--full] [--repeat N] [--max-travel M]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import defaultdict

from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.motion.world_view import MAX_TRAVEL
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.planner import plan
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan

TARGET_ACTION_S = 0.05  # issue 4
TARGET_SLICE_SERVE_PLAN_S = 1.0  # issue 4
TARGET_PROBLEM_S = 0.1  # issue 30: TAMP median per feasible problem
TARGET_SLICE_SERVE_S = 0.3  # issue 30


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=None, help="realisations per problem (default 1; 3 with --full)")
    add_mode(parser, "three realisations per problem")
    parser.add_argument("--max-travel", type=float, default=MAX_TRAVEL, help="validation resolution in metres")
    args = parser.parse_args()
    print(f"environment: {current_environment().describe()}")
    domain = load_domain()
    cache = KitchenCache(max_travel=args.max_travel)
    replay: dict[str, list[float]] = defaultdict(list)
    per_action: dict[str, list[float]] = defaultdict(list)
    per_task: dict[str, list[float]] = defaultdict(list)
    began = time.perf_counter()
    repeat = args.repeat or (3 if args.full else 1)
    per_problem: list[float] = []
    for problem in [p for p in list_problems() if not p.infeasible]:
        scene = problem.scene()
        steps = plan(domain, problem.ground_truth(domain)).steps
        realised: list[float] = []
        for _ in range(repeat):
            result = realise_plan(steps, scene, TampBudget(), cache=cache)
            if not result.success:
                print(f"{problem.id}: not realised: {result.feedback.message if result.feedback else ''}")
                continue
            per_task[problem.task].append(result.stats.motion_planning_s)
            realised.append(result.stats.motion_planning_s)
            replay[problem.task].append(result.stats.replay_s or 0.0)
            for action in result.stats.actions or ():
                per_action[action.action].append(action.time_s)
        if realised:
            per_problem.append(statistics.median(realised))
    print(f"{'action':14s} {'median ms':>10s} {'n':>5s}")
    for name, times in sorted(per_action.items()):
        print(f"{name:14s} {1000 * statistics.median(times):10.1f} {len(times):5d}")
    print(f"\nmax travel between checks: {1000 * args.max_travel:.1f} mm")
    print(f"{'task (whole plan)':22s} {'median s':>9s} {'replay s':>9s} {'n':>5s}")
    for task, times in per_task.items():
        print(f"{task:22s} {statistics.median(times):9.3f} {statistics.median(replay[task]):9.3f} {len(times):5d}")
    print(f"\nwall time {time.perf_counter() - began:.1f} s")
    serve = per_task.get("slice_and_serve", [float("nan")])
    print_measures([
        Measure("motion planning per action", statistics.median([t for v in per_action.values() for t in v]),
                TARGET_ACTION_S),
        Measure("motion planning per feasible problem", statistics.median(per_problem), TARGET_PROBLEM_S,
                note=f"n={len(per_problem)}"),
        Measure("Slice and Serve per problem", statistics.median(serve), TARGET_SLICE_SERVE_S),
        Measure("  (issue 4's bound for a Slice and Serve plan)", statistics.median(serve), TARGET_SLICE_SERVE_PLAN_S),
    ])


if __name__ == "__main__":
    main()
