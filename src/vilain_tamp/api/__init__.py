"""The public Python API: one call for each thing the `vilain-tamp` command does.

In the spirit of unified-planning's `shortcuts`: plain functions over the layers, with the
packaged cooking domain, the packaged benchmark and offline defaults, so that

    import vilain_tamp as vt
    result = vt.solve("pick_and_place", "pick_place_apple")

plans a built-in problem in an example scene. Arguments take what a person has at hand: a problem
as PDDL text, a file path, a built-in example name or a `Problem`; a scene as a `Scene`, a file
path, an example-scene name or a dict in the scene format. Bad input raises `InputError` (one
line naming what was wrong); a problem that is merely infeasible is a result, not an exception.

Nothing heavy is imported here: MuJoCo, OMPL and the model client are imported by the functions
that need them, when they are called.
"""

from __future__ import annotations

from vilain_tamp.api.budgets import MotionBudget, default_motion_budget, tamp_budget
from vilain_tamp.api.datasets import (
    GenerationChoices,
    benchmark_tasks,
    generate_problems,
    generation_choices,
    generation_params,
    import_dataset,
    import_report_path,
)
from vilain_tamp.api.execution import execute, read_disturbances, read_episode_record
from vilain_tamp.api.inputs import (
    ProblemError,
    SolveResult,
    list_problems,
    list_scenes,
    load_benchmark_problem,
    load_domain,
    load_scene,
    parse_problem,
    plan,
    render,
    solve,
)
from vilain_tamp.api.observation_files import RenderingUnavailable, WrittenObservation, render_to_files
from vilain_tamp.api.pddl import PlannerDefaults, explain_issues, planner_defaults, validate_problem
from vilain_tamp.api.pictures import (
    FailureSnapshots,
    KeyFrames,
    write_episode_key_frames,
    write_episode_page,
    write_solve_pictures,
)
from vilain_tamp.api.runs import episode_spec, run_episode
from vilain_tamp.api.sources import ProblemSource, list_example_problems, read_domain_argument, read_problem_source
from vilain_tamp.api.sweeps import Evaluation, evaluate

__all__ = [
    "Evaluation",
    "FailureSnapshots",
    "GenerationChoices",
    "KeyFrames",
    "MotionBudget",
    "PlannerDefaults",
    "ProblemError",
    "ProblemSource",
    "RenderingUnavailable",
    "SolveResult",
    "WrittenObservation",
    "benchmark_tasks",
    "default_motion_budget",
    "episode_spec",
    "evaluate",
    "execute",
    "explain_issues",
    "generate_problems",
    "generation_choices",
    "generation_params",
    "import_dataset",
    "import_report_path",
    "list_example_problems",
    "list_problems",
    "list_scenes",
    "load_benchmark_problem",
    "load_domain",
    "load_scene",
    "parse_problem",
    "plan",
    "planner_defaults",
    "read_disturbances",
    "read_domain_argument",
    "read_episode_record",
    "read_problem_source",
    "render",
    "render_to_files",
    "run_episode",
    "solve",
    "tamp_budget",
    "validate_problem",
    "write_episode_key_frames",
    "write_episode_page",
    "write_solve_pictures",
]
