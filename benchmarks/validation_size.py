"""Validation time against problem size: `vilain-tamp validate` on problems with growing object counts.

Run: python benchmarks/validation_size.py [--sizes 100,1000,10000,60000] [--fact-sizes 100,1000,10000,30000]
[--repeats N] [--full]. Writes cooking problems with N extra foods (N objects; the "+facts" rows
also give each food an `At` fact), then prints the median of the runs of `validate_problem` (our
strict reader and the unified-planning cross-check, what `vilain-tamp validate` runs) and of our
reader alone, with the time per object. Linear validation shows as a flat (or falling) µs/object
column. Last, issue 30's measure: the whole `vilain-tamp validate` process on a problem at the
input limit (0.94 MB, 40,002 objects, 40,001 initial facts), its median beside the 5 s target.
Half a minute by default (the quick series); about a minute with --full.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py
from startup import _cli  # benchmarks/startup.py: the console script, as a user starts it
from symbolic import median_time  # benchmarks/symbolic.py: the scripts run from this folder

from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.symbolic import load_domain, validate_problem
from vilain_tamp.symbolic.guard import MAX_PROBLEM_BYTES

DEFAULT_SIZES = "100,1000,10000,60000"
DEFAULT_FACT_SIZES = "100,1000,10000,30000"  # 40,000 indented facts pass the 1 MB guard: see the limit row
QUICK_SIZES, QUICK_FACT_SIZES = "1000,60000", "1000,30000"
TARGET_LIMIT_S = 5.0  # issue 30: `vilain-tamp validate` at the input limit
LIMIT_FOODS = 39_992  # with the scene's 10 objects: 40,002 objects, and 40,001 facts


def problem_text(foods: int, facts: bool) -> str:
    """A valid cooking problem with `foods` extra food objects (and one `At` fact each)."""
    names = [f"f{i}" for i in range(foods)]
    extra = "".join(f"  (At {name} tray)\n" for name in names) if facts else ""
    return (
        "(define (problem size_benchmark)\n (:domain cooking)\n (:objects\n"
        "  a_bot b_bot - robot\n  tray cutting_board knife_holder plate plate2 bowl - location\n"
        f"  carrot {' '.join(names)} - food\n  knife - tool)\n"
        " (:init\n  (At carrot tray)\n  (At knife knife_holder)\n  (HandEmpty a_bot)\n  (HandEmpty b_bot)\n"
        "  (isNotFree knife_holder)\n  (isNotFree tray)\n  (isWorkspace cutting_board)\n  (ToolHolder knife_holder)\n"
        f"{extra}"
        " )\n (:goal (and (isSliced carrot))))\n"
    )


def limit_problem_text() -> str:
    """Issue 30's problem at the input limit: one food and one fact a line, no indentation."""
    names = [f"f{i}" for i in range(LIMIT_FOODS)]
    text = problem_text(0, False).replace("  carrot  - food", "  carrot " + " ".join(names) + " - food")
    facts = "".join(f"(At {name} tray)\n" for name in names) + "(isWorkspace bowl)\n"
    return text.replace(" )\n (:goal", facts + " )\n (:goal")


def time_limit_process(repeats: int) -> tuple[list[float], list[float]]:
    """Wall and CPU seconds of whole `vilain-tamp validate` processes on the limit problem.

    The CPU seconds (user + system, of the process) are what a quiet machine's wall time would be
    close to; on a shared machine the wall time also counts waiting for a core.
    """
    with tempfile.TemporaryDirectory(prefix="vilain-validation-") as scratch:
        path = Path(scratch) / "limit.pddl"
        path.write_text(limit_problem_text())
        size = path.stat().st_size
        assert size <= MAX_PROBLEM_BYTES, size
        times, cpu = [], []
        for _ in range(repeats):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            began = time.perf_counter()
            done = subprocess.run(_cli() + ["validate", str(path)], capture_output=True, text=True)
            times.append(time.perf_counter() - began)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
            if done.returncode != 0:
                raise SystemExit(f"validate exited {done.returncode}: {(done.stdout + done.stderr).strip()[-400:]}")
        print(f"limit problem: {size:,} bytes; {done.stdout.strip()}")
    return times, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default=DEFAULT_SIZES, help=f"object counts (default {DEFAULT_SIZES})")
    parser.add_argument("--fact-sizes", default=DEFAULT_FACT_SIZES,
                        help=f"object counts with one fact each (default {DEFAULT_FACT_SIZES})")
    parser.add_argument("--repeats", type=int, default=3, help="runs per measurement (default 3)")
    add_mode(parser, "the --sizes and --fact-sizes series (default: the quick ones)")
    args = parser.parse_args()
    if not args.full:
        args.sizes, args.fact_sizes = QUICK_SIZES, QUICK_FACT_SIZES
    print(f"environment: {current_environment().describe()}")
    series = {False: [int(size) for size in args.sizes.split(",")],
              True: [int(size) for size in args.fact_sizes.split(",")]}
    repeats = max(1, args.repeats)
    domain = load_domain()
    validate_problem(problem_text(10, False), domain)  # the first cross-check imports unified-planning

    print(f"validation time against problem size, median of {repeats} runs")
    header = f"{'objects':>8} {'shape':<8}{'bytes':>10}{'validate s':>12}{'reader s':>10}{'µs/object':>11}"
    print(header)
    print("-" * len(header))
    for facts, sizes in series.items():
        for size in sizes:
            text = problem_text(size, facts)
            if len(text.encode()) > MAX_PROBLEM_BYTES:
                print(f"{size:>8} {'+facts' if facts else 'objects':<8}{'> 1 MB guard, not measured':>43}")
                continue
            reports = []
            full = median_time(lambda: reports.append(validate_problem(text, domain)), repeats)
            assert reports[0].valid, reports[0].render()
            reader = median_time(lambda: validate_problem(text, domain, cross_check=False), repeats)
            objects = len(reports[0].problem.objects) if reports[0].problem else size
            print(f"{objects:>8} {'+facts' if facts else 'objects':<8}{len(text.encode()):>10,}{full:>12.3f}"
                  f"{reader:>10.3f}{1e6 * full / objects:>11.1f}")

    print()
    times, cpu = time_limit_process(repeats)
    print_measures([
        Measure("vilain-tamp validate at the input limit", statistics.median(times), TARGET_LIMIT_S,
                note=f"min {min(times):.2f}, max {max(times):.2f}, n={repeats}"),
        Measure("  the same, CPU seconds of the process", statistics.median(cpu), TARGET_LIMIT_S),
    ])


if __name__ == "__main__":
    main()
