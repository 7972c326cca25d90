"""Wall time of the rules-interpreter sweep over the whole benchmark, and TAMP time per problem.

Run: python benchmarks/evaluation.py [--workers W] [--max-cp 0,3] [--keep DIR]
Runs `vilain-tamp eval --interpreter rules --max-cp 0,3` over every task into a temporary
directory (one fresh process per episode), then prints the sweep's wall time, the success rates
per task and N_CP,max, and the median TAMP time (task + motion planning, from the episode
records) per problem.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

from bench_mode import Measure, print_measures  # noqa: E402  # benchmarks/bench_mode.py

from vilain_tamp.benchmark.dataset import TASKS  # noqa: E402
from vilain_tamp.contract.environment_probe import current_environment  # noqa: E402
from vilain_tamp.evaluation import SweepGrid, default_workers, expand, read_results, rebuild, run_sweep  # noqa: E402
from vilain_tamp.pipeline.methods import MethodSettings  # noqa: E402

#: issue 16: the rules sweep (then 96 episodes, now 116: 58 problems x N_CP,max 0 and 3) in 8 s wall
TARGET_SWEEP_S = 8.0
TARGET_EPISODE_S = 3.0  # issue 30: no episode of the packaged benchmark over 3 s
TARGET_PROBLEM_S = 0.1  # issue 30: TAMP median per feasible problem
TARGET_SLICE_SERVE_S = 0.3  # issue 30


def tamp_seconds(record: dict) -> float:
    return float(record["time"]["task_planning_s"]) + float(record["time"]["motion_planning_s"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=default_workers(), help="worker processes (default: CPUs)")
    parser.add_argument("--max-cp", default="0,3", help="N_CP,max values (default 0,3)")
    parser.add_argument("--keep", metavar="DIR", help="write the sweep here instead of a temporary directory")
    args = parser.parse_args()
    print(f"environment: {current_environment().describe()}")
    max_cps = tuple(sorted({int(v) for v in args.max_cp.split(",")}))

    with tempfile.TemporaryDirectory(prefix="vilain-eval-") as scratch:
        out = Path(args.keep or scratch)
        grid = SweepGrid(tasks=TASKS, settings=(MethodSettings(),), max_cps=max_cps, icls=(0,))
        jobs = expand(grid)
        outcome = run_sweep(jobs, out, workers=args.workers, resume=bool(args.keep), show_progress=False)
        summary = rebuild(out).summary
        lines = read_results(out / "results.jsonl").lines
        per_problem: dict[tuple[str, int], list[float]] = {}
        episodes: list[float] = []
        feasible: set[tuple[str, int]] = set()
        for line in lines:
            record = json.loads((out / line.episode).read_text())
            key = (line.key.task, line.key.problem)
            per_problem.setdefault(key, []).append(tamp_seconds(record))
            episodes.append(float(record["time"]["total_s"]))
            if record.get("success"):
                feasible.add(key)

    print(f"rules-interpreter sweep: {len(jobs)} episodes ({len(per_problem)} problems × N_CP,max {max_cps}), "
          f"{args.workers} workers: wall time {outcome.wall_s:.1f} s "
          f"({outcome.wall_s / max(1, len(jobs)):.2f} s an episode)")
    if outcome.failed:
        print(f"{len(outcome.failed)} episodes could not run, e.g. {outcome.failed[0][1]}")
    print(f"{'task':<22}" + "".join(f"{'SR N=' + str(cp):>10}" for cp in max_cps) + f"{'median TAMP s':>15}")
    rates = {(r.task, r.max_cp): r.success_rate for r in summary.rows}
    for task in (*TASKS, "overall"):
        medians = [statistics.median(v) for (t, _), v in per_problem.items() if t == task or task == "overall"]
        cells = "".join(f"{100 * rates.get((task, cp), float('nan')):>9.1f}%" for cp in max_cps)
        print(f"{task:<22}{cells}{statistics.median(medians) if medians else float('nan'):>15.3f}")
    busy = sum(sum(v) for v in per_problem.values())
    solved = [statistics.median(v) for key, v in per_problem.items() if key in feasible]
    serve = [statistics.median(v) for key, v in per_problem.items() if key in feasible and key[0] == "slice_and_serve"]
    print_measures([
        Measure("rules sweep, wall (one run)", outcome.wall_s, TARGET_SWEEP_S, note=f"{len(jobs)} episodes"),
        Measure("episode", statistics.median(episodes), TARGET_EPISODE_S),
        Measure("  the longest (no episode over 3 s)", max(episodes), TARGET_EPISODE_S),
        Measure("TAMP per solved problem", statistics.median(solved) if solved else float("nan"), TARGET_PROBLEM_S,
                note=f"n={len(solved)}"),
        Measure("  Slice and Serve", statistics.median(serve) if serve else float("nan"), TARGET_SLICE_SERVE_S),
    ])
    print(f"  TAMP time summed over the episodes {busy:.1f} s, i.e. {busy / max(1, args.workers):.1f} s on "
          f"{args.workers} workers; the rest is process start-up, record writing and the slowest worker's tail")
    print("median TAMP time per problem (task + motion planning, median over its episodes):")
    for (task, number), values in sorted(per_problem.items(), key=lambda kv: (TASKS.index(kv[0][0]), kv[0][1])):
        print(f"  {task}/{number:02d}: {statistics.median(values):.3f} s")


if __name__ == "__main__":
    main()
