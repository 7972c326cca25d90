"""Median motion-planning time per action kind and per whole plan, on the benchmark's ground truth.

Targets (issue 4): median <= 50 ms per action, <= 1 s for a slice-and-serve plan, on 2 cores.
Whole-plan times include the dense re-validation of the finished solution, shown on its own too.
`--max-travel` sets the validation resolution (default 5 mm; 0.03 is about as coarse as the former
0.03 rad joint step), to show what the denser checks cost.
Run: .venv/bin/python benchmarks/tamp.py [--repeat N] [--max-travel M]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import defaultdict

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.motion.world_view import MAX_TRAVEL
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.planner import plan
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--max-travel", type=float, default=MAX_TRAVEL, help="validation resolution in metres")
    args = parser.parse_args()
    print(f"environment: {current_environment().describe()}")
    domain = load_domain()
    cache = KitchenCache(max_travel=args.max_travel)
    replay: dict[str, list[float]] = defaultdict(list)
    per_action: dict[str, list[float]] = defaultdict(list)
    per_task: dict[str, list[float]] = defaultdict(list)
    began = time.perf_counter()
    for problem in [p for p in list_problems() if not p.infeasible]:
        scene = problem.scene()
        steps = plan(domain, problem.ground_truth(domain)).steps
        for _ in range(args.repeat):
            result = realise_plan(steps, scene, TampBudget(), cache=cache)
            if not result.success:
                print(f"{problem.id}: not realised: {result.feedback.message if result.feedback else ''}")
                continue
            per_task[problem.task].append(result.stats.motion_planning_s)
            replay[problem.task].append(result.stats.replay_s or 0.0)
            for action in result.stats.actions or ():
                per_action[action.action].append(action.time_s)
    print(f"{'action':14s} {'median ms':>10s} {'n':>5s}")
    for name, times in sorted(per_action.items()):
        print(f"{name:14s} {1000 * statistics.median(times):10.1f} {len(times):5d}")
    print(f"\nmax travel between checks: {1000 * args.max_travel:.1f} mm")
    print(f"{'task (whole plan)':22s} {'median s':>9s} {'replay s':>9s} {'n':>5s}")
    for task, times in per_task.items():
        print(f"{task:22s} {statistics.median(times):9.3f} {statistics.median(replay[task]):9.3f} {len(times):5d}")
    print(f"\nall actions: median {1000 * statistics.median([t for v in per_action.values() for t in v]):.1f} ms; "
          f"wall time {time.perf_counter() - began:.1f} s")


if __name__ == "__main__":
    main()
