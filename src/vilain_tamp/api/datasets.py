"""The benchmark's tasks, importing the authors' dataset and generating new problems, as
`vilain-tamp dataset` does them (the problems themselves: `list_problems`,
`load_benchmark_problem`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.curation.generate.params import Params
    from vilain_tamp.curation.importer.report import ImportReport

__all__ = ["GenerationChoices", "benchmark_tasks", "generate_problems", "generation_choices", "generation_params",
           "import_dataset", "import_report_path"]


@dataclass(frozen=True)
class GenerationChoices:
    """What the problem generator offers: its tasks, food shapes and traps, and the counted
    budget (collision queries) and wall-clock safety limit (s) of each labelling motion search."""

    tasks: tuple[str, ...]
    shapes: tuple[str, ...]
    traps: tuple[str, ...]
    label_queries: int
    label_wall_clock_s: float


def benchmark_tasks() -> tuple[str, ...]:
    """Every task of the packaged benchmark, the paper's five first."""
    from vilain_tamp.benchmark.dataset import ALL_TASKS

    return tuple(ALL_TASKS)


def import_dataset(source: str | Path, out: str | Path, *, force: bool = False) -> ImportReport:
    """Import the authors' dataset layout at `source` into this benchmark's layout at `out`; the
    report says what happened to every file."""
    from vilain_tamp.curation.importer.importer import import_dataset as run_import

    return run_import(source, out, force=force)


def import_report_path(out: str | Path) -> Path:
    """Where `import_dataset` writes its report under `out`."""
    from vilain_tamp.curation.importer.report import REPORT_NAME

    return Path(out) / REPORT_NAME


def generation_choices() -> GenerationChoices:
    """The generator's tasks, shapes, traps and labelling budget, for help texts and flags."""
    from vilain_tamp.curation.generate import params

    return GenerationChoices(tuple(params.GENERATED_TASKS), tuple(params.SHAPES), tuple(params.TRAPS),
                             params.LABEL_QUERIES, params.LABEL_WALL_CLOCK_S)


def generation_params(task: str, n: int, *, seed: int, foods: tuple[int, int], distractors: int, motion_s: float,
                      shapes: str, traps: str, observation: bool, motion_queries: int) -> Params:
    """The generator's parameters, the shapes and traps given as comma lists ('all' for every one;
    no traps when `traps` is blank); an unknown name is an `InputError` naming --shapes or --traps."""
    from vilain_tamp.curation.generate.params import SHAPES, TRAPS, Params, names_list

    chosen_shapes = names_list(shapes, SHAPES, "--shapes")
    chosen_traps = names_list(traps, TRAPS, "--traps") if traps.strip() else ()
    return Params(task, n, seed, foods, distractors, motion_s, chosen_shapes, chosen_traps, observation,
                  motion_queries)


def generate_problems(params: Params, out: str | Path, *, log: Callable[[dict[str, Any]], None] | None = None,
                      workers: int | None = None) -> dict[str, Any]:
    """Write the problems `params` asks for under OUT/<task>/, each labelled by planning it in
    `workers` processes at once; returns the generator's report (`problems`, `labels`,
    `skipped`), and calls `log` with each problem's row as it is labelled."""
    from vilain_tamp.curation.generate.generator import generate

    return generate(params, out, log=log, workers=workers)
