"""Success against box noise when TAMP plans on perceived poses (issue 17, item 4).

Each episode runs the rules interpreter with `poses="perceived"`: every item's box (the scene's
own, as the benchmark's boxes.json) is shifted by Gaussian noise of S normalised image units
(seeded), the planning scene's positions come from the depth inside the boxes, and TAMP plans on
it; the interpreter still reads the true scene. Printed per noise level: the success rate with
no corrective planning and with N_CP,max = 3, the median position error of the perceived items
and the failure modes. Quick mode: a few problems, 2 seeds.
Run: MUJOCO_GL=egl .venv/bin/python benchmarks/perception_noise.py [--quick] [--noise 0,0.01,0.02,0.05]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import Counter

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.pipeline.episode import EpisodeSpec
from vilain_tamp.pipeline.methods import MethodSettings, run_with
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.knowledge import load_knowledge
from vilain_tamp.tamp.solve import KitchenCache, TampBudget

QUICK_TASKS = ("pick_and_place", "slice_and_serve")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 problems of pick_and_place and slice_and_serve, 2 seeds")
    parser.add_argument("--noise", default="0,0.01,0.02,0.05", help="comma-separated box noise levels")
    parser.add_argument("--seeds", type=int, default=None)
    parser.add_argument("--max-cp", default="0,3", help="comma-separated N_CP,max values")
    args = parser.parse_args()
    print(f"environment: {current_environment().describe()}")
    levels = [float(v) for v in args.noise.split(",")]
    max_cps = [int(v) for v in args.max_cp.split(",")]
    seeds = args.seeds or (2 if args.quick else 5)
    problems = [p for p in list_problems() if not p.infeasible]
    if args.quick:
        problems = [p for task in QUICK_TASKS for p in [q for q in problems if q.task == task][:3]]
    domain, knowledge = load_domain(), load_knowledge()
    print(f"{len(problems)} problems x {seeds} seeds; noise levels {levels}; N_CP,max {max_cps}")
    print(f"{'noise':>6} {'cp':>3} {'success':>8} {'median err m':>13} {'median s':>9}  failure modes")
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
                    errors += [p["error_m"] for p in first]
            rate = sum(outcomes) / max(len(outcomes), 1)
            err = statistics.median(errors) if errors else float("nan")
            shown = ", ".join(f"{k} {v}" for k, v in modes.most_common()) or "-"
            print(f"{level:>6.3f} {max_cp:>3d} {rate:>8.0%} {err:>13.4f} {statistics.median(times):>9.2f}  {shown}")


if __name__ == "__main__":
    main()
