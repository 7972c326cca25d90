"""summary.json and report.md (with its figures), rebuilt from results.jsonl alone.

The sweep calls this when it ends and `--report-only` calls it on its own, so the outputs of a
resumed, interrupted or hand-repaired sweep are always those of the lines in results.jsonl.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from vilain_tamp.evaluation.prices import sweep_prices
from vilain_tamp.evaluation.report import write_report
from vilain_tamp.evaluation.results_file import RESULTS_NAME, SkippedLine, read_results
from vilain_tamp.evaluation.summary import Summary, summarize
from vilain_tamp.evaluation.sweep_environment import sweep_environments

SUMMARY_NAME = "summary.json"


@dataclass
class Outputs:
    """What was rebuilt, and which lines of results.jsonl were skipped."""

    summary: Summary
    summary_path: Path
    report_path: Path
    skipped: list[SkippedLine]


def rebuild(out: Path, benchmark: str | Path | None = None) -> Outputs:
    """Read out/results.jsonl and write out/summary.json, out/report.md and the PNGs.

    `benchmark` is the directory the sweep ran on (None: the packaged benchmark); the report
    lists that benchmark's problems posed as infeasible. A price table the sweep was given
    (out/prices.json, from `--prices`) adds the costs. The environments are the sweep's
    (out/environment.json), not this process's: a rebuild elsewhere still describes the sweep.
    """
    results = read_results(out / RESULTS_NAME)
    summary = summarize(results.lines, [s.number for s in results.skipped], sweep_prices(out))
    summary.environments = sweep_environments(out, has_results=bool(results.lines or results.skipped))
    out.mkdir(parents=True, exist_ok=True)
    summary_path = summary.write(out / SUMMARY_NAME)
    report_path = write_report(summary, out, benchmark=benchmark)
    return Outputs(summary, summary_path, report_path, results.skipped)
