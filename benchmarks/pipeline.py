"""The rules interpreter on all 48 problems, with and without corrective planning.

Prints, per task, the success rate with N_CP,max = 3 and with N_CP,max = 0, the problems whose
traps need a correction, and the median and the longest episode beside issue 30's 3 s.
Run: .venv/bin/python benchmarks/pipeline.py (about 2 minutes)
"""

from __future__ import annotations

import statistics
import time
from collections import defaultdict

from bench_mode import Measure, print_measures  # benchmarks/bench_mode.py

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.pipeline.methods import MethodSettings, run_with

TARGET_EPISODE_S = 3.0  # issue 30: no episode of the packaged benchmark over 3 s


def main() -> None:
    print(f"environment: {current_environment().describe()}")
    began = time.perf_counter()
    results: dict[tuple[str, int], list[bool]] = defaultdict(list)
    times: list[float] = []
    needs_correction = []
    for problem in list_problems():
        spec = problem.episode_spec()
        with_cp = run_with(MethodSettings(), spec, max_cp=3, seed=0)
        without = run_with(MethodSettings(), spec, max_cp=0, seed=0)
        results[(problem.task, 3)].append(with_cp.success)
        results[(problem.task, 0)].append(without.success)
        times += [with_cp.time.total_s or 0.0, without.time.total_s or 0.0]
        if with_cp.success and not without.success:
            needs_correction.append(f"{problem.id} ({len(with_cp.attempts) - 1} correction(s))")
    print(f"{'task':22s} {'SR cp=3':>8s} {'SR cp=0':>8s}")
    for task in dict.fromkeys(t for t, _ in results):
        sr3 = 100 * sum(results[(task, 3)]) / len(results[(task, 3)])
        sr0 = 100 * sum(results[(task, 0)]) / len(results[(task, 0)])
        print(f"{task:22s} {sr3:7.1f}% {sr0:7.1f}%")
    print("\nproblems whose traps need a correction:", ", ".join(needs_correction) or "none")
    print(f"wall time {time.perf_counter() - began:.1f} s")
    print_measures([
        Measure("episode (N_CP,max 0 and 3)", statistics.median(times), TARGET_EPISODE_S, note=f"n={len(times)}"),
        Measure("  the longest (no episode over 3 s)", max(times), TARGET_EPISODE_S),
    ])


if __name__ == "__main__":
    main()
