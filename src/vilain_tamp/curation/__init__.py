"""Making benchmarks: everything that writes problems in the benchmark layout and labels them by
planning, so it sits above the algorithm (it runs Fast Downward, the motion planner and the
corrective loop) while the packaged data it writes (`vilain_tamp.benchmark`) sits below it.

`build` writes the packaged benchmark from `benchmark/spec.py` (ground truth, checked by
planning); `generate` samples new problems and labels each by planning (`vilain-tamp dataset
generate`); `importer` reads the authors' published layout (`vilain-tamp dataset import`).
Names are imported on first use.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    "import_dataset": ".importer.importer",
    "ImportReport": ".importer.report",
    "generate_problems": ".generate.generator:generate",
    "Params": ".generate.params",
    "ground_truth": ".build",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
