"""Validation time against problem size: `vilain-tamp validate` on problems with growing object counts.

Run: python benchmarks/validation_size.py [--sizes 100,1000,10000,60000] [--fact-sizes 100,1000,5000]
[--repeats N]. Writes cooking problems with N extra foods (N objects; the "+facts" rows also give
each food an `At` fact), then prints the median of the runs of `validate_problem` (our strict
reader and the unified-planning cross-check, what `vilain-tamp validate` runs) and of our reader
alone, with the time per object. Linear validation shows as a flat (or falling) µs/object column.
About a minute with the defaults.
"""

from __future__ import annotations

import argparse

from symbolic import median_time  # benchmarks/symbolic.py: the scripts run from this folder

from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.symbolic import load_domain, validate_problem
from vilain_tamp.symbolic.guard import MAX_PROBLEM_BYTES

DEFAULT_SIZES = "100,1000,10000,60000"
DEFAULT_FACT_SIZES = "100,1000,5000"  # unified-planning reads a fact in ~2 ms: 60k would take minutes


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default=DEFAULT_SIZES, help=f"object counts (default {DEFAULT_SIZES})")
    parser.add_argument("--fact-sizes", default=DEFAULT_FACT_SIZES,
                        help=f"object counts with one fact each (default {DEFAULT_FACT_SIZES})")
    parser.add_argument("--repeats", type=int, default=3, help="runs per measurement (default 3)")
    args = parser.parse_args()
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


if __name__ == "__main__":
    main()
