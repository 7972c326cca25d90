"""The five-task cooking benchmark of the paper (Section V): scenes, instructions, ground truth.

`list_problems` and `load_problem` read the packaged benchmark (or another directory in its
layout, such as an imported or generated one); `spec` is what the packaged problems are made
from. What writes and labels benchmarks runs the planner, so it lives above the algorithm, in
`vilain_tamp.curation`. This package is data: it imports only the contract, the symbolic layer
and the world. Names are imported on first use.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    **{name: ".dataset" for name in (
        "TASKS", "ALL_TASKS", "BenchmarkProblem", "RecordedFailure", "benchmark_dir", "list_problems", "load_problem", "resolve_root", "tasks_in",
    )},
    "ProblemSpec": ".spec",
    "all_specs": ".spec",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
