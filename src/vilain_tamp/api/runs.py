"""The API's episodes: what to solve (`episode_spec`) and one episode of Algorithm 1
(`run_episode`), as the `run` command reads and runs them (the command calls these)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Sequence

from vilain_tamp.api.inputs import SceneLike, load_benchmark_problem, load_domain, load_scene
from vilain_tamp.contract.budgets import MAX_QUERIES, WALL_CLOCK_LIMIT_S
from vilain_tamp.contract.episode import EpisodeSpec
from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.benchmark.dataset import BenchmarkProblem
    from vilain_tamp.pipeline.episode import Attempt, EpisodeRecord
    from vilain_tamp.pipeline.methods import MethodSettings
    from vilain_tamp.pipeline.run import GivenProblem

__all__ = ["episode_spec", "run_episode"]


# --------------------------------------------------------------------------- episodes
def method_settings(method: str, interpreter: str, icl: int, model: str | None, base_url: str | None,
                     api_key_env: str | None, detector_model: str | None, detector_base_url: str | None,
                     model_config: str | Path | None, cache_dir: str | Path | None, record: str | Path | None,
                     replay: str | Path | None, protocol: str = "robust", icl_source: str = "same") -> MethodSettings:
    """The `MethodSettings` of `run_episode`'s and `evaluate`'s method keywords (the command builds its
    own from its flags, which say more: sampling, time limits, poses)."""
    from vilain_tamp.pipeline.methods import MethodSettings

    def given(**values: Any) -> dict[str, Any]:
        return {key: value for key, value in values.items() if value is not None}

    def text(value: str | Path | None) -> str | None:
        return None if value is None else str(value)

    return MethodSettings(method=method, interpreter=interpreter, icl=icl,
                          model_flags=given(model=model, base_url=base_url, api_key_env=api_key_env),
                          detector_flags=given(model=detector_model, base_url=detector_base_url),
                          config_file=text(model_config), cache_dir=text(cache_dir), record=text(record),
                          replay=text(replay), protocol=protocol, icl_source=icl_source)


def episode_spec(
    problem: BenchmarkProblem | str | None = None,
    *,
    task: str | None = None,
    number: int | None = None,
    scene: SceneLike | None = None,
    instruction: str | None = None,
    paraphrase: int | None = None,
    robots: Sequence[str] | None = None,
    benchmark: str | Path | None = None,
) -> EpisodeSpec:
    """What one episode solves, as `run_episode` reads it: a benchmark problem (a `BenchmarkProblem`,
    an id such as "pick_and_place/01", or `task` and `number`, in `benchmark` or the packaged one;
    its instruction unless `instruction` or its `paraphrase`-th paraphrase is given), or a `scene`
    with an `instruction` (no ground truth then). `robots` restricts the arms."""
    chosen = tuple(robots) if robots else None
    if scene is None:
        bench = _benchmark_problem(problem, task, number, benchmark)
        return bench.episode_spec(instruction, paraphrase=paraphrase, robots=chosen, domain=load_domain())
    if problem is not None or task is not None or number is not None or benchmark is not None:
        raise InputError("give either a scene or a benchmark problem, not both", argument="scene")
    if not instruction:
        raise InputError("a scene needs an instruction", argument="instruction")
    the_scene = load_scene(scene)
    for robot in chosen or ():
        if robot not in the_scene.robot_names:
            raise InputError(f"no robot '{robot}' in the scene (robots: {', '.join(the_scene.robot_names)})",
                             argument="robots")
    source = str(scene) if isinstance(scene, (str, Path)) else the_scene.name
    return EpisodeSpec(instruction, the_scene, None, chosen, scene_source=source)


def run_episode(
    problem: BenchmarkProblem | EpisodeSpec | str | None = None,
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
    protocol: str = "robust",
    initial_problem: str | Path | GivenProblem | None = None,
    icl: int = 0,
    icl_source: str = "same",
    model: str | None = None,
    base_url: str | None = None,
    api_key_env: str | None = None,
    detector_model: str | None = None,
    detector_base_url: str | None = None,
    model_config: str | Path | None = None,
    cache_dir: str | Path | None = ".vilain-cache",
    record: str | Path | None = None,
    replay: str | Path | None = None,
    settings: MethodSettings | None = None,
    image_png: bytes | None = None,
    out: str | Path | None = None,
    progress: Callable[[Attempt], None] | None = None,
) -> EpisodeRecord:
    """One episode of Algorithm 1 (interpret, TAMP, up to `max_cp` corrective revisions), as `vilain-tamp run`.

    What to solve: as `episode_spec` reads it (a benchmark problem, or a `scene` with an
    `instruction`), or an `EpisodeSpec` it made. The method is the rules interpreter (offline) by
    default; `interpreter="vilain"` or `method="baseline"` use a model reached as the `run`
    command's flags say (`model`, `base_url`, `replay`, ...), or `settings`, a `MethodSettings`
    (as the command builds from all its flags), instead of those keywords. `protocol` "paper" runs
    Algorithm 1 as written (docs/design.md), "robust" the default loop; `initial_problem` (a PDDL
    file, or a `GivenProblem`) replaces ViLaIn-INITIAL: corrective planning starts from it. `out` writes
    episode.json (and observation.png when an image was rendered); `progress` is called after
    every attempt. Returns the `EpisodeRecord` (see docs/episode-record.md).
    """
    from vilain_tamp.pipeline.methods import render_observation_png, run_with
    from vilain_tamp.tamp.solve import TampBudget

    if max_cp < 0:
        raise InputError(f"must be 0 or more, got {max_cp}", argument="max_cp")
    if isinstance(problem, EpisodeSpec):
        if any(value is not None for value in (task, number, scene, instruction, paraphrase, robots, benchmark)):
            raise InputError("an EpisodeSpec says what to solve: give no task, number, scene, instruction, "
                             "paraphrase, robots or benchmark with it", argument="problem")
        spec = problem
    else:
        spec = episode_spec(problem, task=task, number=number, scene=scene, instruction=instruction,
                            paraphrase=paraphrase, robots=robots, benchmark=benchmark)
    keywords = method_settings(method, interpreter, icl, model, base_url, api_key_env, detector_model,
                                detector_base_url, model_config, cache_dir, record, replay, protocol, icl_source)
    if settings is not None and keywords != _default_settings():
        raise InputError("give either settings or the method keywords (method, interpreter, model, ...), not both",
                         argument="settings")
    settings = settings or keywords
    settings.check()
    given = given_problem(initial_problem)
    # a model shown the problem's photo needs no render (the record names the photo it saw)
    photo_shown = settings.needs_model() and spec.photo is not None and settings.observation != "render"
    rendered = image_png is None and not photo_shown and (out is not None or settings.needs_model())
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
                       image_png=image_png, progress=progress, image_source="render" if rendered else "given",
                       initial_problem=given)
    if out is not None:
        folder = Path(out)
        folder.mkdir(parents=True, exist_ok=True)
        if rendered and image_png is not None:
            (folder / "observation.png").write_bytes(image_png)
        episode.write(folder / "episode.json")
    return episode


def given_problem(initial_problem: str | Path | GivenProblem | None) -> GivenProblem | None:
    """The problem an episode starts from: a `GivenProblem` as is, or a PDDL file's text (its path the
    source). The text is not judged here: TAMP validates it like any proposal, and corrective
    planning revises it when it does not validate."""
    from vilain_tamp.pipeline.run import GivenProblem
    from vilain_tamp.symbolic.guard import MAX_PROBLEM_BYTES, read_limited

    if initial_problem is None or isinstance(initial_problem, GivenProblem):
        return initial_problem
    if not isinstance(initial_problem, (str, Path)):
        raise InputError(f"expected a PDDL file's path or a GivenProblem, got {type(initial_problem).__name__}",
                         argument="initial_problem")
    path = Path(initial_problem)
    if not path.is_file():
        raise InputError("no such problem file", where=str(path), argument="initial_problem")
    data = read_limited(path)
    if len(data) > MAX_PROBLEM_BYTES:
        raise InputError(f"larger than {MAX_PROBLEM_BYTES:,} bytes; a problem is a few kilobytes", where=str(path),
                         argument="initial_problem")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError(f"not UTF-8 text (byte {error.start})", where=str(path), argument="initial_problem") from None
    return GivenProblem(text, str(path))


def _default_settings() -> MethodSettings:
    """The settings of `run_episode`'s default method keywords."""
    return method_settings("vilain-tamp", "rules", 0, None, None, None, None, None, None, ".vilain-cache", None, None)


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
        raise InputError("say what to solve: a benchmark problem (its id, or a task and a problem number), "
                         "or a scene and an instruction")
    return load_benchmark_problem(task, number, benchmark)


