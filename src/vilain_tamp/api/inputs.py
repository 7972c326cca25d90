"""The API's inputs and one-shot calls: domains, scenes, problems, planning, solving, the
benchmark's problems and rendering (see vilain_tamp/api/__init__.py)."""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence, Union

from vilain_tamp.api.sources import ProblemSource
from vilain_tamp.contract.budgets import MAX_QUERIES, WALL_CLOCK_LIMIT_S
from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.benchmark.dataset import BenchmarkProblem
    from vilain_tamp.contract.feedback import Feedback
    from vilain_tamp.contract.issues import Issue
    from vilain_tamp.contract.stats import Stats
    from vilain_tamp.motion.core import Segment
    from vilain_tamp.symbolic.domain import Domain
    from vilain_tamp.symbolic.planner import PlannerResult
    from vilain_tamp.symbolic.plans import PlanStep
    from vilain_tamp.symbolic.problem.value import Problem
    from vilain_tamp.tamp.solve import TampBudget
    from vilain_tamp.world.camera import CameraFrame
    from vilain_tamp.world.scene.types import Scene

__all__ = ["ProblemError", "SolveResult", "list_problems", "list_scenes", "load_benchmark_problem", "load_domain", "load_scene", "parse_problem", "plan", "render", "solve"]

ProblemLike = Union["Problem", ProblemSource, str, Path]
SceneLike = Union["Scene", str, Path, Mapping[str, Any]]


class ProblemError(InputError):
    """A PDDL problem that does not validate against the domain; `issues` says why, with positions."""

    def __init__(self, issues: Sequence[Issue], *, where: str | None = None) -> None:
        self.issues = list(issues)
        first = self.issues[0].render() if self.issues else "no usable problem"
        more = f" (and {len(self.issues) - 1} more issues)" if len(self.issues) > 1 else ""
        super().__init__(f"invalid problem: {first}{more}", where=where)


# --------------------------------------------------------------------------- loading
@functools.lru_cache(maxsize=1)
def _packaged_domain() -> Domain:
    from vilain_tamp.symbolic.domain import load_domain as read_domain

    return read_domain(None)


def load_domain(path: str | Path | None = None) -> Domain:
    """The PDDL domain in `path`, or the packaged cooking domain (parsed once) when None."""
    if path is None:
        return _packaged_domain()
    from vilain_tamp.symbolic.domain import load_domain as read_domain

    return read_domain(path)


def list_scenes() -> list[str]:
    """Names of the example scenes shipped with the package (usable wherever a scene is asked for)."""
    from vilain_tamp.world.scene.examples import list_example_scenes

    return list_example_scenes()


def load_scene(scene: SceneLike) -> Scene:
    """A `Scene` from a `Scene` (returned as is), a scene file, an example-scene name or a dict.

    Every field is checked (see docs/scene-format.md); a bad one raises `SceneError` naming its
    JSON path.
    """
    from vilain_tamp.world.scene.examples import resolve_scene
    from vilain_tamp.world.scene.reader import parse
    from vilain_tamp.world.scene.types import Scene

    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, Mapping):
        return parse(dict(scene), "<dict>")
    if isinstance(scene, (str, Path)):
        return resolve_scene(scene)
    raise InputError(f"expected a Scene, a scene file, an example-scene name or a dict, got {type(scene).__name__}")


def _problem_input(problem: ProblemLike) -> tuple[Problem | str, str | None]:
    """A `Problem` as is, or the PDDL text of text / a file / a built-in example / a
    `ProblemSource` (a command line's problem), with its source."""
    from vilain_tamp.symbolic.problem.value import Problem

    if isinstance(problem, Problem):
        return problem, None
    if isinstance(problem, ProblemSource):
        return problem.text, problem.shown
    if isinstance(problem, str) and "(" in problem:
        return problem, None
    if isinstance(problem, (str, Path)):
        from vilain_tamp.symbolic.examples import example_problem_path, list_example_problems
        from vilain_tamp.symbolic.guard import read_limited

        path = Path(problem)
        if not path.exists() and isinstance(problem, str) and len(path.parts) == 1:
            stem = problem[:-5] if problem.lower().endswith(".pddl") else problem
            if stem.lower() not in {name.lower() for name in list_example_problems()}:
                raise InputError(f"{problem}: no such problem file or built-in example problem "
                                 f"(examples: {', '.join(list_example_problems())})")
            path = example_problem_path(stem)
        if not path.exists():
            raise InputError("no such problem file", where=str(path))
        return read_limited(path).decode("utf-8", errors="replace"), str(path)
    raise InputError(f"expected a Problem, PDDL text, a file path or an example name, got {type(problem).__name__}")


def parse_problem(problem: ProblemLike, domain: Domain | None = None) -> Problem:
    """A `Problem` from PDDL text, a file, a built-in example name or a `Problem`, validated strictly.

    Raises `ProblemError` (an `InputError`) listing every issue with its line and column;
    `vilain_tamp.symbolic.validate_problem` returns the issues instead of raising.
    """
    from vilain_tamp.symbolic.problem.parse import parse_problem as read_problem
    from vilain_tamp.symbolic.problem.value import Problem

    value, source = _problem_input(problem)
    if isinstance(value, Problem):
        return value
    parsed = read_problem(value, domain or load_domain())
    if parsed.problem is None:
        raise ProblemError(parsed.issues, where=source)
    return parsed.problem


# --------------------------------------------------------------------------- planning
def plan(
    problem: ProblemLike,
    domain: Domain | None = None,
    *,
    time_limit_s: float = 30.0,
    memory_limit_mb: int = 2048,
    search: str | None = None,
) -> PlannerResult:
    """Fast Downward on a problem (text, file, example name, `ProblemSource` or `Problem`):
    status, steps, time.

    Never raises for a bad problem: an invalid one comes back with status `invalid_input` and its
    issues, an unsolvable one with status `unsolvable`. A `ProblemSource`'s bytes are read as they
    are, so that the strict reader names bytes that are not UTF-8.
    """
    from vilain_tamp.symbolic.planner import DEFAULT_SEARCH, plan as fast_downward

    value: Problem | str | bytes = problem.data if isinstance(problem, ProblemSource) else _problem_input(problem)[0]
    return fast_downward(domain or load_domain(), value, time_limit_s, memory_limit_mb, DEFAULT_SEARCH if search is None else search)


@dataclass(frozen=True)
class SolveResult:
    """The outcome of `solve`: a verified plan with its joint trajectories, or the feedback.

    `plan` is the symbolic plan (also on failure at the motion level, where it is the skeleton
    that could not be realised); `trajectories` are the verified motion segments (empty unless
    `success`); `feedback` explains a failure at three levels (`feedback.render()`); `stats` (a
    `vilain_tamp.contract.Stats`) holds times (`task_planning_s`, `motion_planning_s`, `total_s`) and
    counts.
    """

    success: bool
    plan: tuple[PlanStep, ...]
    trajectories: tuple[Segment, ...]
    feedback: Feedback | None
    stats: Stats
    scene: Scene
    problem: Problem | None  # None when the problem text did not validate

    @property
    def message(self) -> str:
        """The synthesized failure message ("" on success)."""
        return self.feedback.message if self.feedback else ""

    def explain(self) -> str:
        """The numbered plan on success, else the three feedback levels as one text."""
        if self.feedback is not None:
            return self.feedback.render()
        return "\n".join(f"{i}) {step}" for i, step in enumerate(self.plan, 1))

    def to_dict(self, with_trajectories: bool = False) -> dict[str, Any]:
        """The JSON form of `vilain-tamp tamp --json` (trajectories only if asked): the TAMP result's."""
        from vilain_tamp.tamp.solve import result_dict

        return result_dict(self.success, self.plan, self.trajectories, self.feedback, self.stats, with_trajectories)


def solve(
    problem: ProblemLike,
    scene: SceneLike,
    *,
    domain: Domain | None = None,
    seed: int = 0,
    motion_time_s: float = WALL_CLOCK_LIMIT_S,
    task_time_limit_s: float = 20.0,
    budget: TampBudget | None = None,
    motion_queries: int = MAX_QUERIES,
) -> SolveResult:
    """Task and motion planning (the paper's TAMP(P)): Fast Downward, then both arms' motions.

    `problem`: PDDL text, a file, a built-in example name or a `Problem`; `scene`: a `Scene`, a
    file, an example-scene name or a dict. The motion search is bounded by `motion_queries`
    collision queries (counted work: the same answer on any machine); `motion_time_s` is only its
    wall-clock safety limit. `budget` (a `TampBudget`) replaces `seed`, `motion_time_s`,
    `motion_queries` and `task_time_limit_s` when given.
    """
    from vilain_tamp.symbolic.problem.parse import parse_problem as read_problem
    from vilain_tamp.symbolic.problem.value import Problem
    from vilain_tamp.tamp.solve import TampBudget, solve as tamp_solve

    the_scene = load_scene(scene)
    the_domain = domain or load_domain()
    value, _ = _problem_input(problem)
    budget = budget or TampBudget(task_time_limit_s=task_time_limit_s, motion_time_s=motion_time_s, seed=seed,
                                  motion_queries=motion_queries)
    result = tamp_solve(the_domain, value, the_scene, budget)
    parsed = value if isinstance(value, Problem) else read_problem(value, the_domain).problem
    return SolveResult(result.success, result.plan, result.trajectories, result.feedback, result.stats, the_scene,
                       parsed)


# --------------------------------------------------------------------------- the benchmark
def list_problems(task: str | None = None, benchmark: str | Path | None = None) -> list[BenchmarkProblem]:
    """The benchmark problems of a task (all tasks when None), packaged or in a `benchmark` directory."""
    from vilain_tamp.benchmark.dataset import list_problems as listed

    return listed(task, benchmark)


def load_benchmark_problem(task: str, number: int | None = None,
                           benchmark: str | Path | None = None) -> BenchmarkProblem:
    """One benchmark problem, as `("pick_and_place", 1)` or by its id `"pick_and_place/01"`."""
    from vilain_tamp.benchmark.dataset import load_problem

    if number is None:
        name, _, digits = task.partition("/")
        if not digits or not (digits.isascii() and digits.isdigit()):
            raise InputError(f"expected a problem id such as pick_and_place/01, or a task and a number, got {task!r}")
        task, number = name, int(digits)
    return load_problem(task, number, benchmark)


# --------------------------------------------------------------------------- rendering
def render(scene: SceneLike, *, size: Sequence[int] = (1280, 720), annotate: bool = False,
           out: str | Path | None = None) -> CameraFrame:
    """The fixed front camera's frame of a scene's initial state: RGB, depth, labels, boxes.

    `out` also writes the RGB image as PNG. Raises `RenderingUnavailable` when no offscreen
    OpenGL library (EGL or OSMesa) can be loaded.
    """
    # importing vilain_tamp.world (the camera's package) first sets MUJOCO_GL before MuJoCo loads
    from vilain_tamp.world.camera import render as camera_render, save_png
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.state import initial_state

    the_scene = load_scene(scene)
    model = build_model(the_scene)
    frame = camera_render(model, initial_state(model, the_scene), size=size, annotate=annotate)
    if out is not None:
        save_png(frame.rgb, out)
    return frame
