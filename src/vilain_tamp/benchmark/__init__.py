"""The five-task cooking benchmark of the paper (Section V): scenes, instructions, ground truth.

`list_problems` and `load_problem` read the packaged benchmark (or another directory in its
layout); `spec` and `build` are where the packaged problems come from; `import_dataset` reads
the authors' published layout (`vilain-tamp dataset import`). Names are imported on first use.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".dataset" for name in (
        "TASKS", "ALL_TASKS", "BenchmarkProblem", "RecordedFailure", "benchmark_dir", "list_problems", "load_problem", "resolve_root", "tasks_in",
    )},
    "ProblemSpec": ".spec",
    "all_specs": ".spec",
    "import_dataset": ".importer",
    "ImportReport": ".import_report",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
