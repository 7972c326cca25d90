"""vilain-tamp: a grounded vision-language interpreter for bimanual task and motion planning.

An instruction and a scene of the dual-arm kitchen become a PDDL problem (an interpreter), a plan
(Fast Downward), and collision-free motions for both UR5e arms (a task constructor), with
structured feedback and corrective planning when something is infeasible (the paper's
Algorithm 1). The Python API mirrors the `vilain-tamp` command:

    load_domain(path=None)            the PDDL domain (default: the packaged cooking domain)
    load_scene(scene)                 a Scene from a file, an example-scene name or a dict
    list_scenes()                     the example scenes shipped with the package
    parse_problem(problem, domain)    a validated Problem from PDDL text, a file or an example name
    plan(problem, domain)             Fast Downward: a PlannerResult (status, steps, time)
    solve(problem, scene, ...)        task and motion planning: a SolveResult (plan, trajectories,
                                      feedback, stats)
    episode_spec(problem, ...)        what one episode solves (a benchmark problem, or a scene and
                                      an instruction): an EpisodeSpec
    run_episode(problem, ...)         one episode of Algorithm 1 (rules interpreter offline by
                                      default): an EpisodeRecord
    evaluate(out, ...)                a benchmark sweep with results.jsonl, summary.json, report.md
    list_problems(task, benchmark)    the benchmark problems of the five tasks
    load_benchmark_problem(task, n)   one benchmark problem, also by id ("pick_and_place/01")
    render(scene, size, annotate)     the front camera's CameraFrame (RGB, depth, boxes)
    execute(episode, disturb=...)     the verified plan in MuJoCo physics: an ExecutionRecord
    register_skill(SkillSpec(...))    declare a new skill for an action of your domain
                                      (docs/adding-a-skill.md)

Example::

    import vilain_tamp as vt
    result = vt.solve("pick_and_place", "pick_place_apple")   # built-in problem, example scene
    print(result.success, [str(step) for step in result.plan])
    record = vt.run_episode("pick_and_place/01", max_cp=0)
    print(record.success, record.plan)

Importing the package is cheap: the names above are loaded on first use, and MuJoCo, OMPL and
the model client only when a function needs them. Bad input raises `InputError` with a one-line
message. Documentation: docs/api.md, docs/adding-a-skill.md, docs/scene-format.md,
docs/episode-record.md, docs/design.md.

Layers (dependencies point downward only): interface (cli, api) -> pipeline/evaluation ->
interpretation (interpreter, models) -> execution -> tamp -> motion -> world | symbolic, with
the shared records (failures, feedback, their kinds) in `contract`, below them all.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable

__version__ = "0.1.0"


def _lazy_exports(package: str, exports: dict[str, str]) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """A module `__getattr__` and `__dir__` that import each exported name on first use.

    `exports` maps a public name to the module defining it (relative to `package`, e.g.
    ".scene"), optionally with the attribute after a colon when the public name is an alias
    (".scene:load"). A loaded name is stored in the package, so it is looked up only once.
    """

    def __getattr__(name: str) -> object:
        """Import an exported name on first use (PEP 562); AttributeError for any other name."""
        target = exports.get(name)
        if target is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module_name, _, attribute = target.partition(":")
        value = getattr(importlib.import_module(module_name, package), attribute or name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        """The package's names, the exported ones included before they are loaded."""
        return sorted(set(vars(sys.modules[package])) | set(exports))

    return __getattr__, __dir__


_EXPORTS = {
    # the API (vilain_tamp/api/: inputs.py, sources.py, pddl.py, observation_files.py, pictures.py, datasets.py, budgets.py, runs.py, sweeps.py, execution.py)
    **{name: ".api" for name in (
        "Evaluation", "PlannerDefaults", "ProblemError", "ProblemSource", "RenderingUnavailable", "SolveResult",
        "WrittenObservation", "episode_spec", "evaluate", "execute", "explain_issues", "list_example_problems",
        "list_problems", "list_scenes", "load_benchmark_problem", "load_domain", "load_scene", "parse_problem",
        "plan", "planner_defaults", "read_domain_argument", "read_problem_source", "render", "render_to_files",
        "run_episode", "solve", "validate_problem", "FailureSnapshots", "KeyFrames",
        "write_episode_key_frames", "write_episode_page", "write_solve_pictures", "GenerationChoices",
        "benchmark_tasks", "generate_problems", "generation_choices", "generation_params", "import_dataset",
        "import_report_path", "read_disturbances", "read_episode_record", "MotionBudget",
        "default_motion_budget", "tamp_budget",
    )},
    # the types its functions take and return
    "InputError": ".errors",
    "Domain": ".symbolic.domain",
    "Problem": ".symbolic.problem",
    "PlanStep": ".symbolic.plans",
    "PlannerResult": ".symbolic.planner",
    "Scene": ".world.scene",
    "SceneError": ".world.scene",
    "CameraFrame": ".world.camera",
    "Observation": ".perception.observation",
    **{name: ".contract" for name in ("Failure", "FailureKind", "Feedback", "FeedbackKind", "FeedbackSource")},
    "TampBudget": ".tamp.solve",
    # declaring a skill (docs/adding-a-skill.md)
    "SkillSpec": ".motion.skill_spec",
    "ExecutionClass": ".contract",
    **{name: ".motion.skills" for name in ("register_skill", "skill_for")},
    "EpisodeRecord": ".pipeline.episode",
    "EpisodeSpec": ".contract.episode",
    "BenchmarkProblem": ".benchmark.dataset",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
