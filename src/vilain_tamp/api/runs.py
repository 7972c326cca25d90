"""The API's long-running calls: one episode of Algorithm 1 (`run_episode`) and a sweep over
the benchmark (`evaluate`), built as the `run` and `eval` commands build them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Iterable, Sequence

from vilain_tamp.api.inputs import SceneLike, load_benchmark_problem, load_domain, load_scene
from vilain_tamp.contract.budgets import MAX_QUERIES, WALL_CLOCK_LIMIT_S
from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.benchmark.dataset import BenchmarkProblem
    from vilain_tamp.evaluation.availability import Refusal
    from vilain_tamp.evaluation.runner import SweepOutcome
    from vilain_tamp.evaluation.summary import Summary
    from vilain_tamp.pipeline.episode import Attempt, EpisodeRecord
    from vilain_tamp.pipeline.methods import MethodSettings

__all__ = ["Evaluation", "evaluate", "run_episode"]


# --------------------------------------------------------------------------- episodes
def _method_settings(method: str, interpreter: str, icl: int, model: str | None, base_url: str | None,
                     api_key_env: str | None, detector_model: str | None, detector_base_url: str | None,
                     model_config: str | Path | None, cache_dir: str | Path | None, record: str | Path | None,
                     replay: str | Path | None) -> MethodSettings:
    """The `MethodSettings` the CLI builds from the same flags (`cli/episode_commands.method_settings`)."""
    from vilain_tamp.pipeline.methods import MethodSettings

    def given(**values: Any) -> dict[str, Any]:
        return {key: value for key, value in values.items() if value is not None}

    def text(value: str | Path | None) -> str | None:
        return None if value is None else str(value)

    return MethodSettings(method=method, interpreter=interpreter, icl=icl,
                          model_flags=given(model=model, base_url=base_url, api_key_env=api_key_env),
                          detector_flags=given(model=detector_model, base_url=detector_base_url),
                          config_file=text(model_config), cache_dir=text(cache_dir), record=text(record),
                          replay=text(replay))


def run_episode(
    problem: BenchmarkProblem | str | None = None,
    *,
    task: str | None = None,
    number: int | None = None,
    scene: SceneLike | None = None,
    instruction: str | None = None,
    paraphrase: int | None = None,
    robots: Sequence[str] | None = None,
    benchmark: str | Path | None = None,
    interpreter: str = "rules",
    method: str = "vilain-tamp",
    max_cp: int = 3,
    seed: int = 0,
    motion_time_s: float = WALL_CLOCK_LIMIT_S,
    motion_queries: int = MAX_QUERIES,
    icl: int = 0,
    model: str | None = None,
    base_url: str | None = None,
    api_key_env: str | None = None,
    detector_model: str | None = None,
    detector_base_url: str | None = None,
    model_config: str | Path | None = None,
    cache_dir: str | Path | None = ".vilain-cache",
    record: str | Path | None = None,
    replay: str | Path | None = None,
    image_png: bytes | None = None,
    out: str | Path | None = None,
    progress: Callable[[Attempt], None] | None = None,
) -> EpisodeRecord:
    """One episode of Algorithm 1 (interpret, TAMP, up to `max_cp` corrective revisions), as `vilain-tamp run`.

    What to solve: a benchmark problem (a `BenchmarkProblem`, an id such as "pick_and_place/01",
    or `task` and `number`; its instruction unless `instruction` or `paraphrase` is given), or a
    `scene` with an `instruction`. The method is the rules interpreter (offline) by default;
    `interpreter="vilain"` or `method="baseline"` use a model reached as the `run` command's
    flags say (`model`, `base_url`, `replay`, ...). `out` writes episode.json (and
    observation.png when an image was rendered); `progress` is called after every attempt.
    Returns the `EpisodeRecord` (see docs/episode-record.md).
    """
    from vilain_tamp.pipeline.episode import EpisodeSpec
    from vilain_tamp.pipeline.methods import render_observation_png, run_with
    from vilain_tamp.tamp.solve import TampBudget

    if max_cp < 0:
        raise InputError(f"max_cp must be 0 or more, got {max_cp}")
    chosen = tuple(robots) if robots else None
    if scene is not None:
        if problem is not None or task is not None or number is not None:
            raise InputError("give either a scene or a benchmark problem (problem, or task and number), not both")
        if not instruction:
            raise InputError("a scene needs an instruction")
        the_scene = load_scene(scene)
        for robot in chosen or ():
            if robot not in the_scene.robot_names:
                raise InputError(f"robots: no robot '{robot}' in the scene (robots: {', '.join(the_scene.robot_names)})")
        source = str(scene) if isinstance(scene, (str, Path)) else the_scene.name
        spec = EpisodeSpec(instruction, the_scene, None, chosen, scene_source=source)
    else:
        bench = _benchmark_problem(problem, task, number, benchmark)
        spec = bench.episode_spec(instruction, paraphrase=paraphrase, robots=chosen, domain=load_domain())
    settings = _method_settings(method, interpreter, icl, model, base_url, api_key_env, detector_model,
                                detector_base_url, model_config, cache_dir, record, replay)
    settings.check()
    rendered = image_png is None and (out is not None or settings.needs_model())
    if rendered:
        from vilain_tamp.world.gl import RenderingUnavailable

        try:
            image_png = render_observation_png(spec.scene)
        except RenderingUnavailable:
            if settings.needs_model():  # a model must see the image; the rules interpreter does without
                raise
            rendered = False
    budget = TampBudget(motion_time_s=motion_time_s, seed=seed, motion_queries=motion_queries)
    episode = run_with(settings, spec, max_cp=max_cp, seed=seed, budget=budget, domain=load_domain(),
                       image_png=image_png, progress=progress)
    if out is not None:
        folder = Path(out)
        folder.mkdir(parents=True, exist_ok=True)
        if rendered and image_png is not None:
            (folder / "observation.png").write_bytes(image_png)
        episode.write(folder / "episode.json")
    return episode


def _benchmark_problem(problem: BenchmarkProblem | str | None, task: str | None, number: int | None,
                       benchmark: str | Path | None) -> BenchmarkProblem:
    from vilain_tamp.benchmark.dataset import BenchmarkProblem

    if isinstance(problem, BenchmarkProblem):
        if task is not None or number is not None:
            raise InputError("give either a BenchmarkProblem or task and number, not both")
        return problem
    if isinstance(problem, str):
        if task is not None or number is not None:
            raise InputError("give either a problem id or task and number, not both")
        return load_benchmark_problem(problem, None, benchmark)
    if problem is not None:
        raise InputError(f"expected a BenchmarkProblem or a problem id such as pick_and_place/01, "
                         f"got {type(problem).__name__}")
    if task is None or number is None:
        raise InputError("say what to solve: a problem (id or BenchmarkProblem), task and number, "
                         "or a scene and an instruction")
    return load_benchmark_problem(task, number, benchmark)


# --------------------------------------------------------------------------- evaluation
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
        raise InputError(f"{what}: expected whole numbers of at least 0, got {value!r}")
    return tuple(sorted(set(values)))


def evaluate(
    out: str | Path,
    *,
    tasks: str | Iterable[str] = "all",
    methods: str | Iterable[str] = ("vilain-tamp",),
    interpreters: str | Iterable[str] = ("rules",),
    max_cp: int | Iterable[int] = (0, 1, 3),
    icl: int | Iterable[int] = (0,),
    samples: int = 1,
    seed: int = 0,
    problems: Iterable[int] | None = None,
    limit: int | None = None,
    benchmark: str | Path | None = None,
    workers: int | None = None,
    backend: str = "local",
    address: str | None = None,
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
    else on a local one started for the sweep; docs/ray.md), with the same results as "local".
    Methods that cannot run (no model endpoint, say) are left out and listed in `refused`; when
    none can run, `InputError`.
    """
    from vilain_tamp.benchmark.dataset import TASKS, resolve_root, tasks_in
    from vilain_tamp.evaluation import SweepGrid, default_workers, expand, run_sweep, split_runnable
    from vilain_tamp.pipeline.methods import INTERPRETERS, METHODS

    folder = Path(out)
    if folder.exists() and not folder.is_dir():
        raise InputError(f"out: {folder} is a file, not a directory")
    root = str(resolve_root(benchmark)) if benchmark is not None else None
    if report_only:
        if not (folder / "results.jsonl").is_file():
            raise InputError(f"no results.jsonl in {folder}: run the sweep first")
        outputs = _rebuilt(folder, root)
        return Evaluation(folder, outputs.summary, outputs.summary_path, outputs.report_path, None)
    if isinstance(tasks, str) and tasks.strip() == "all":
        chosen = tasks_in(root) if root else list(TASKS)
    else:
        chosen = _names(tasks)
    if not chosen:
        raise InputError("tasks: name at least one task, or all")
    for task in chosen:
        if task not in TASKS:
            raise InputError(f"tasks: no task '{task}' (tasks: {', '.join(TASKS)}, or all)")
    wanted_methods, wanted_interpreters = _names(methods), _names(interpreters)
    for what, given, known in (("methods", wanted_methods, METHODS), ("interpreters", wanted_interpreters, INTERPRETERS)):
        if not given:
            raise InputError(f"{what}: name at least one of {', '.join(known)}")
        for name in given:
            if name not in known:
                raise InputError(f"{what}: unknown value '{name}' (choose from {', '.join(known)})")
    if samples < 1 or seed < 0 or (workers is not None and workers < 1) or (limit is not None and limit < 1):
        raise InputError("samples, workers and limit must be at least 1, seed at least 0")
    if not motion_time_s > 0:
        raise InputError(f"motion_time_s must be positive, got {motion_time_s}")
    if not motion_queries >= 1:
        raise InputError(f"motion_queries must be at least 1, got {motion_queries}")
    candidates = [_method_settings(m, i, 0, model, base_url, api_key_env, detector_model, detector_base_url,
                                   model_config, cache_dir, record, replay)
                  for m in wanted_methods for i in wanted_interpreters]
    runnable, refused = split_runnable(candidates)
    if not runnable:
        raise InputError("; ".join(refusal.line() for refusal in refused))
    grid = SweepGrid(tasks=tuple(chosen), settings=tuple(runnable), max_cps=_counts(max_cp, "max_cp"),
                     icls=_counts(icl, "icl"), samples=samples, seed=seed, limit=limit,
                     problems=_counts(list(problems), "problems") if problems is not None else None,
                     motion_time_s=float(motion_time_s), motion_queries=int(motion_queries), benchmark=root)
    jobs = expand(grid)
    if not jobs:
        raise InputError("the sweep has no episodes")
    local = backend == "local"
    outcome = run_sweep(jobs, folder, workers=workers or default_workers() if local else workers, resume=resume,
                        show_progress=show_progress, backend=backend, address=address,
                        allow_environment_change=allow_environment_change)
    outputs = _rebuilt(folder, root)
    return Evaluation(folder, outputs.summary, outputs.summary_path, outputs.report_path, outcome, tuple(refused))


def _rebuilt(folder: Path, root: str | None):
    """summary.json and report.md from results.jsonl, then the episode pages and index.html, as the CLI."""
    from vilain_tamp.evaluation import rebuild
    from vilain_tamp.pages.sweep_episodes import write_sweep_pages

    outputs = rebuild(folder, benchmark=root)
    write_sweep_pages(folder)
    return outputs


