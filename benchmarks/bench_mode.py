"""What the benchmarks share: a quick default beside a `--full` study, and medians beside targets.

`make bench` runs every script as it starts by default, the quick set (issue 30: the whole suite
within 15 minutes); `make bench FULL=1` passes `--full` to the scripts that have a long study.
Every script ends with a table of its medians beside their targets (`print_measures`), a target
of None printed as such: no issue has set one for that measure.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass


def add_mode(parser: argparse.ArgumentParser, full_help: str) -> None:
    """`--full` for the long study; `--quick`, the default, still accepted from older scripts."""
    parser.add_argument("--full", action="store_true", help=full_help)
    parser.add_argument("--quick", action="store_true", help="the default: the quick set (kept for old scripts)")


@dataclass(frozen=True)
class Measure:
    """One measured median and the target an issue set for it (None: no target set)."""

    name: str
    median: float
    target: float | None
    unit: str = "s"
    note: str = ""


def print_measures(measures: list[Measure]) -> None:
    """The closing table: measure, median, target, and whether the target is met."""
    print(f"\n{'measure':44s} {'median':>10s} {'target':>10s}")
    for measure in measures:
        target = "none set" if measure.target is None else f"{measure.target:.3f}{measure.unit}"
        verdict = "" if measure.target is None else ("  met" if measure.median <= measure.target else "  MISSED")
        note = f"  ({measure.note})" if measure.note else ""
        value = f"{measure.median:.3f}{measure.unit}"
        print(f"{measure.name:44s} {value:>10s} {target:>10s}{verdict}{note}")
