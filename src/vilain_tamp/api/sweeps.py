"""The API's sweeps: `evaluate`, a benchmark sweep as `vilain-tamp eval` runs it, and what it
reads of its arguments (`sweep_tasks`, `sweep_methods`), which the command reads with too."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Iterable

from vilain_tamp.api.runs import method_settings
from vilain_tamp.contract.budgets import MAX_QUERIES, WALL_CLOCK_LIMIT_S
from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.evaluation.availability import Refusal
    from vilain_tamp.evaluation.outputs import Outputs
    from vilain_tamp.evaluation.runner import SweepOutcome
    from vilain_tamp.evaluation.summary import Summary

__all__ = ["Evaluation", "evaluate", "sweep_methods", "sweep_tasks"]


@dataclass(frozen=True)
class Evaluation:
    """What `evaluate` did and wrote: the summary (one row per task and setting), files, refusals."""

    out: Path
    summary: Summary
    summary_path: Path
    report_path: Path
    outcome: SweepOutcome | None  # None when only the report was rebuilt
    refused: tuple[Refusal, ...] = ()  # requested methods that could not run, with the reason

    @property
    def results_path(self) -> Path:
        """out/results.jsonl: one line per episode."""
        return self.out / "results.jsonl"


def _names(value: str | Iterable[str]) -> list[str]:
    items = value.split(",") if isinstance(value, str) else list(value)
    return list(dict.fromkeys(item.strip() for item in items if item.strip()))


def _counts(value: int | Iterable[int], what: str) -> tuple[int, ...]:
    values = [value] if isinstance(value, int) else list(value)
    if not values or any(isinstance(v, bool) or not isinstance(v, int) or v < 0 for v in values):
        raise InputError(f"expected whole numbers of at least 0, got {value!r}", argument=what)
    return tuple(sorted(set(values)))


def sweep_tasks(tasks: str | Iterable[str], benchmark: str | Path | None = None) -> tuple[tuple[str, ...], str | None]:
    """The tasks a sweep runs ("all": every task, or those `benchmark` has problems of) and the
    benchmark directory it reads (None: the packaged one)."""
    from vilain_tamp.benchmark.dataset import ALL_TASKS, TASKS, resolve_root, tasks_in

    root = str(resolve_root(benchmark)) if benchmark is not None else None
    if isinstance(tasks, str) and tasks.strip() == "all":
        chosen = tasks_in(root) if root else list(TASKS)
        if not chosen:
            raise InputError(f"{root} holds no problems of any task ({', '.join(ALL_TASKS)})", argument="benchmark")
    else:
        chosen = _names(tasks)
    if not chosen:
        raise InputError("name at least one task, or all", argument="tasks")
    for task in chosen:
        if task not in ALL_TASKS:
            raise InputError(f"no task '{task}' (tasks: {', '.join(ALL_TASKS)}, or all)", argument="tasks")
    return tuple(chosen), root


def sweep_methods(methods: str | Iterable[str], interpreters: str | Iterable[str]) -> list[tuple[str, str]]:
    """Every (method, interpreter) pair a sweep asks for, each name checked against the registries."""
    from vilain_tamp.pipeline.methods import INTERPRETERS, METHODS

    wanted_methods, wanted_interpreters = _names(methods), _names(interpreters)
    for what, given, known in (("methods", wanted_methods, METHODS), ("interpreters", wanted_interpreters, INTERPRETERS)):
        if not given:
            raise InputError(f"name at least one of {', '.join(known)}", argument=what)
        for name in given:
            if name not in known:
                raise InputError(f"unknown value '{name}' (choose from {', '.join(known)})", argument=what)
    return [(m, i) for m in wanted_methods for i in wanted_interpreters]


def evaluate(
    out: str | Path,
    *,
    tasks: str | Iterable[str] = "all",
    methods: str | Iterable[str] = ("vilain-tamp",),
    interpreters: str | Iterable[str] = ("rules",),
    max_cp: int | Iterable[int] = (0, 1, 3),
    icl: int | Iterable[int] = (0,),
    icl_source: str = "same",
    protocol: str = "robust",
    from_recorded_failures: bool = False,
    samples: int = 1,
    seed: int = 0,
    problems: Iterable[int] | None = None,
    limit: int | None = None,
    benchmark: str | Path | None = None,
    workers: int | None = None,
    backend: str = "local",
    address: str | None = None,
    ray_workers: str | None = None,
    motion_time_s: float = WALL_CLOCK_LIMIT_S,
    motion_queries: int = MAX_QUERIES,
    resume: bool = False,
    allow_environment_change: bool = False,
    report_only: bool = False,
    show_progress: bool = False,
    model: str | None = None,
    base_url: str | None = None,
    api_key_env: str | None = None,
    detector_model: str | None = None,
    detector_base_url: str | None = None,
    model_config: str | Path | None = None,
    cache_dir: str | Path | None = ".vilain-cache",
    record: str | Path | None = None,
    replay: str | Path | None = None,
) -> Evaluation:
    """A benchmark sweep, as `vilain-tamp eval`: tasks x problems x methods x N_CP,max x ICL x samples.

    Each episode runs in a fresh process and is appended to out/results.jsonl at once (its record
    to out/episodes/); out/summary.json and out/report.md (with figures) are then rebuilt from
    results.jsonl, with out/index.html and a page per episode. `resume` continues an interrupted
    sweep (refused with `InputError` when this environment differs from the sweep's in the code,
    Python or an engine's version, unless `allow_environment_change`); `report_only` only rebuilds.
    `backend` "ray" runs the episodes as Ray tasks (the `ray` extra; on the cluster at `address`,
    else on a local one started for the sweep; docs/ray.md), with the same results as "local";
    `ray_workers` "warm" (the default) or "fresh" says how (docs/ray.md).
    Methods that cannot run (no model endpoint, say) are left out and listed in `refused`; when
    none can run, `InputError`. `protocol` "paper" runs Algorithm 1 as written (a sweep runs one:
    out/protocol.json pins it); `from_recorded_failures` starts each problem's episodes from each of
    its recorded wrong interpretations; `icl_source` says where in-context examples come from.
    """
    from vilain_tamp.benchmark.dataset import resolve_root
    from vilain_tamp.evaluation.availability import split_runnable
    from vilain_tamp.evaluation.grid import SweepGrid, expand
    from vilain_tamp.evaluation.runner import default_workers, run_sweep

    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"{folder} is a file, not a directory", argument="out")
    if report_only:
        root = str(resolve_root(benchmark)) if benchmark is not None else None
        if not (folder / "results.jsonl").is_file():
            raise InputError(f"no results.jsonl in {folder}: run the sweep first")
        outputs = _rebuilt(folder, root)
        return Evaluation(folder, outputs.summary, outputs.summary_path, outputs.report_path, None)
    chosen, root = sweep_tasks(tasks, benchmark)
    pairs = sweep_methods(methods, interpreters)
    if samples < 1 or seed < 0 or (workers is not None and workers < 1) or (limit is not None and limit < 1):
        raise InputError("samples, workers and limit must be at least 1, seed at least 0")
    if not motion_time_s > 0:
        raise InputError(f"motion_time_s must be positive, got {motion_time_s}")
    if not motion_queries >= 1:
        raise InputError(f"motion_queries must be at least 1, got {motion_queries}")
    if from_recorded_failures and any(m == "baseline" for m, _ in pairs):
        raise InputError("the baseline writes plans, not problems: it cannot start from a recorded failure",
                         argument="from_recorded_failures")
    candidates = [method_settings(m, i, 0, model, base_url, api_key_env, detector_model, detector_base_url,
                                   model_config, cache_dir, record, replay, protocol, icl_source)
                  for m, i in pairs]
    from vilain_tamp.pipeline.icl import check_icl_source
    from vilain_tamp.pipeline.protocol import protocol_named

    protocol_named(protocol)
    check_icl_source(icl_source)
    runnable, refused = split_runnable(candidates)
    if not runnable:
        raise InputError("; ".join(refusal.line() for refusal in refused))
    grid = SweepGrid(tasks=chosen, settings=tuple(runnable), max_cps=_counts(max_cp, "max_cp"),
                     icls=_counts(icl, "icl"), samples=samples, seed=seed, limit=limit,
                     problems=_counts(list(problems), "problems") if problems is not None else None,
                     motion_time_s=float(motion_time_s), motion_queries=int(motion_queries), benchmark=root,
                     from_recorded_failures=from_recorded_failures)
    jobs = expand(grid)
    if not jobs:
        raise InputError("the sweep has no episodes" + (" (no problem swept has recorded failures)"
                                                         if from_recorded_failures else ""))
    from vilain_tamp.evaluation.grid import refuse_unservable
    from vilain_tamp.evaluation.results_file import SweepLock
    from vilain_tamp.evaluation.runner import check_backend

    refuse_unservable(jobs)
    from vilain_tamp.evaluation.sweep_pins import pin_sweep

    check_backend(backend, address, ray_workers)  # before anything is written
    with SweepLock(folder):
        # the API asks the model as the CLI's defaults do (true poses, project prompts): pinned all the
        # same, so that a resume through the API of a CLI sweep that asked otherwise is refused
        pin_sweep(folder, resume=resume, protocol=protocol, from_recorded_failures=from_recorded_failures,
                  icl_source=icl_source)
    local = backend == "local"
    outcome = run_sweep(jobs, folder, workers=workers or default_workers() if local else workers, resume=resume,
                        show_progress=show_progress, backend=backend, address=address, ray_workers=ray_workers,
                        allow_environment_change=allow_environment_change)
    outputs = _rebuilt(folder, root)
    return Evaluation(folder, outputs.summary, outputs.summary_path, outputs.report_path, outcome, tuple(refused))


def _rebuilt(folder: Path, root: str | None) -> Outputs:
    """summary.json and report.md from results.jsonl, then the episode pages and index.html, as the CLI."""
    from vilain_tamp.evaluation.outputs import rebuild
    from vilain_tamp.pages.sweep_episodes import write_sweep_pages

    outputs = rebuild(folder, benchmark=root)
    write_sweep_pages(folder)
    return outputs


