"""Success against box noise when TAMP plans on perceived poses (issue 17, item 4).

Each episode runs the rules interpreter with `poses="perceived"`: every item's box (the scene's
own, as the benchmark's boxes.json) is shifted by Gaussian noise of S normalised image units
(seeded), the planning scene's positions come from the depth inside the boxes, and TAMP plans on
it; the interpreter still reads the true scene. Printed per noise level: the success rate with
no corrective planning and with N_CP,max = 3, the median position error of the perceived items
and the failure modes; last, the median and the longest episode beside issue 30's 3 s.
By default the quick set: 3 problems each of pick_and_place and slice_and_serve, 2 seeds (about
2 minutes); --full: every feasible problem, 5 seeds (26 minutes on 2 cores).
Run: MUJOCO_GL=egl .venv/bin/python benchmarks/perception_noise.py [--full] [--noise 0,0.01,0.02,0.05]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import Counter

from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.pipeline.episode import EpisodeSpec
from vilain_tamp.pipeline.methods import MethodSettings, run_with
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.knowledge import load_knowledge
from vilain_tamp.tamp.solve import KitchenCache, TampBudget

QUICK_TASKS = ("pick_and_place", "slice_and_serve")
TARGET_EPISODE_S = 3.0  # issue 30: no episode of the packaged benchmark over 3 s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_mode(parser, "every feasible problem, 5 seeds (default: 3 problems of pick_and_place and slice_and_serve, 2 seeds)")
    parser.add_argument("--noise", default="0,0.01,0.02,0.05", help="comma-separated box noise levels")
    parser.add_argument("--seeds", type=int, default=None)
    parser.add_argument("--max-cp", default="0,3", help="comma-separated N_CP,max values")
    args = parser.parse_args()
    print(f"environment: {current_environment().describe()}")
    levels = [float(v) for v in args.noise.split(",")]
    max_cps = [int(v) for v in args.max_cp.split(",")]
    seeds = args.seeds or (5 if args.full else 2)
    problems = [p for p in list_problems() if not p.infeasible]
    if not args.full:
        problems = [p for task in QUICK_TASKS for p in [q for q in problems if q.task == task][:3]]
    domain, knowledge = load_domain(), load_knowledge()
    print(f"{len(problems)} problems x {seeds} seeds; noise levels {levels}; N_CP,max {max_cps}")
    print(f"{'noise':>6} {'cp':>3} {'success':>8} {'median err m':>13} {'median s':>9}  failure modes")
    every: list[float] = []
    for level in levels:
        for max_cp in max_cps:
            outcomes, errors, times, modes = [], [], [], Counter()
            for problem in problems:
                scene = problem.scene()
                cache = KitchenCache()
                spec = EpisodeSpec(problem.instruction, scene, problem.ground_truth(domain), problem.robots,
                                   problem.task, problem.number, problem.id)
                for seed in range(seeds):
                    began = time.perf_counter()
                    settings = MethodSettings(poses="perceived", box_noise=level)
                    record = run_with(settings, spec, max_cp=max_cp, seed=seed, budget=TampBudget(seed=seed, motion_time_s=20),
                                      domain=domain, knowledge=knowledge, cache=cache)
                    times.append(time.perf_counter() - began)
                    outcomes.append(record.success)
                    if not record.success:
                        modes[record.failure_mode or "none"] += 1
                    first = (record.attempts[0].stats.perceived_poses or ()) if record.attempts else ()
                    errors += [p.error_m for p in first]
            every += times
            rate = sum(outcomes) / max(len(outcomes), 1)
            err = statistics.median(errors) if errors else float("nan")
            shown = ", ".join(f"{k} {v}" for k, v in modes.most_common()) or "-"
            print(f"{level:>6.3f} {max_cp:>3d} {rate:>8.0%} {err:>13.4f} {statistics.median(times):>9.2f}  {shown}")
    print_measures([
        Measure("episode on perceived poses", statistics.median(every), TARGET_EPISODE_S, note=f"n={len(every)}"),
        Measure("  the longest (no episode over 3 s)", max(every), TARGET_EPISODE_S),
    ])


if __name__ == "__main__":
    main()
