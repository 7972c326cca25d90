"""Timings of the symbolic layer on the built-in problems: validation and Fast Downward calls.

Run: python benchmarks/symbolic.py [--repeats N]
Prints the median of N runs per problem for: our strict reader, validation with the
unified-planning cross-check, one Fast Downward call (default search, fast path, cache off), and
plan validation; then the Fast Downward call's median beside issue 16's target (80 ms) and the
driver script's median for comparison.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Callable

from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.symbolic import (
    example_problem_path,
    list_example_problems,
    load_domain,
    plan,
    validate_plan,
    validate_problem,
)
from vilain_tamp.symbolic.planner import DEFAULT_SEARCH

TARGET_FD_CALL_MS = 80.0  # issue 16


def median_time(work: Callable[[], object], repeats: int) -> float:
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        work()
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs per measurement (default 5)")
    args = parser.parse_args()
    print(f"environment: {current_environment().describe()}")
    repeats = max(1, args.repeats)
    domain = load_domain()

    started = time.perf_counter()
    validate_problem(example_problem_path("pick_and_place").read_text(), domain, cross_check=True)
    first_cross_check = time.perf_counter() - started

    print(f"symbolic layer, median of {repeats} runs; Fast Downward search: {DEFAULT_SEARCH}")
    header = f"{'problem':<26}{'reader ms':>11}{'+UP check ms':>14}{'FD call s':>11}{'steps':>12}{'plan check ms':>15}"
    print(header)
    print("-" * len(header))
    rows = []
    driver_times: list[float] = []
    for name in list_example_problems():
        text = example_problem_path(name).read_text()
        reader = median_time(lambda: validate_problem(text, domain, cross_check=False), repeats * 10)
        checked = median_time(lambda: validate_problem(text, domain, cross_check=True), repeats)
        results = []
        fd_time = median_time(lambda: results.append(plan(domain, text, cache=False)), repeats)
        driver_times.append(median_time(lambda: plan(domain, text, fast=False, cache=False), repeats))
        result = results[-1]
        problem = validate_problem(text, domain, cross_check=False).problem
        assert problem is not None
        plan_check = median_time(lambda: validate_plan(domain, problem, result.steps), repeats * 10)
        steps = str(len(result.steps)) if result.solved else result.status
        rows.append((reader, checked, fd_time))
        print(f"{name:<26}{reader * 1e3:>11.2f}{checked * 1e3:>14.1f}{fd_time:>11.3f}{steps:>12}{plan_check * 1e3:>15.3f}")
    print("-" * len(header))
    print(
        f"{'median over problems':<26}{statistics.median(r[0] for r in rows) * 1e3:>11.2f}"
        f"{statistics.median(r[1] for r in rows) * 1e3:>14.1f}{statistics.median(r[2] for r in rows):>11.3f}"
    )
    fd_median = statistics.median(r[2] for r in rows)
    print(f"\n{'measure':44s} {'median':>10s} {'target':>10s}")
    print(f"{'Fast Downward call (fast path, no cache)':44s} {fd_median * 1e3:8.1f}ms {TARGET_FD_CALL_MS:8.1f}ms")
    print(f"{'Fast Downward call (driver script, before)':44s} {statistics.median(driver_times) * 1e3:8.1f}ms")
    print(f"first cross-check in the process (imports unified-planning, builds its grammar): {first_cross_check:.2f} s")


if __name__ == "__main__":
    main()
