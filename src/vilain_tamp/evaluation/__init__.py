"""The evaluation harness: benchmark sweeps, their durable results, metrics, figures and report.

A sweep is the cross product tasks × problems × methods × N_CP,max × ICL × samples
(`expand(SweepGrid(...))`). `run_sweep` runs it in fresh worker processes and appends one line
per episode to results.jsonl; `rebuild` turns results.jsonl into summary.json and report.md.

Names are imported on first use, so a worker process (which imports the `worker` submodule)
does not pay for matplotlib, and the CLI does not pay for the harness unless `eval` runs.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    "Refusal": ".availability", "split_runnable": ".availability",
    "EpisodeJob": ".grid", "SweepGrid": ".grid", "expand": ".grid",
    "EpisodeKey": ".keys",
    "Outputs": ".outputs", "SUMMARY_NAME": ".outputs", "rebuild": ".outputs",
    "ResultLine": ".result_line",
    "RESULTS_NAME": ".results_file", "ReadResults": ".results_file", "ResultsAppender": ".results_file",
    "read_results": ".results_file",
    "SweepOutcome": ".recorder", "default_workers": ".runner", "run_sweep": ".runner",
    "OVERALL": ".summary", "Summary": ".summary", "SummaryRow": ".summary", "summarize": ".summary",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
