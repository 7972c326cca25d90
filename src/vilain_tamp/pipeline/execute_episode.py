"""Executing an episode's verified plan in physics: the scene, plan and goal its record holds, the
trajectories it keeps (or its plan realised again from its scene and seed), an executor, and the
video if one is asked for. `vilain-tamp execute`, `run --execute` and the Python API call this.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Sequence

from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # the planner, physics and scene reader are loaded by the functions that use them
    from vilain_tamp.execution.records import ExecutionRecord
    from vilain_tamp.motion.core import Segment
    from vilain_tamp.pipeline.episode import EpisodeRecord
    from vilain_tamp.pipeline.solution import Solution
    from vilain_tamp.symbolic.logic import Literal
    from vilain_tamp.symbolic.plans import PlanStep
    from vilain_tamp.world.scene.types import Scene

__all__ = ["PlanNotRealised", "execute_episode", "plan_from_record", "stored_segments"]


class PlanNotRealised(RuntimeError):
    """A record without stored trajectories whose plan could not be realised again (the message says why)."""


def plan_from_record(record: EpisodeRecord, source: str = "episode",
                     benchmark: str | None = None) -> tuple[Scene, list[PlanStep], tuple[Literal, ...]]:
    """(scene, plan steps, goal literals) of an episode record with a verified plan; the goal is
    the benchmark's ground truth when the record names its problem, else the final problem's."""
    from vilain_tamp.symbolic.domain import load_domain
    from vilain_tamp.symbolic.plans import parse_plan_text
    from vilain_tamp.symbolic.problem.parse import parse_problem
    from vilain_tamp.world.scene.reader import parse as parse_scene

    if not record.plan_found or not record.scene:
        raise InputError(f"{source}: the episode found no verified plan to execute")
    scene = parse_scene(record.scene, source)
    goal: tuple[Literal, ...] = ()
    final = record.attempts[-1].problem_text if record.attempts else ""
    if record.task and record.problem_id is not None:
        from vilain_tamp.benchmark.dataset import load_problem

        goal = tuple(load_problem(record.task, record.problem_id, benchmark).ground_truth().goal)
    elif final:
        parsed = parse_problem(final, load_domain())
        goal = tuple(parsed.problem.goal) if parsed.problem is not None else ()
    return scene, parse_plan_text("\n".join(record.plan)).steps, goal


def stored_segments(record: EpisodeRecord, steps: Sequence[PlanStep], record_path: str | Path | None = None,
                    source: str = "episode") -> list[Segment] | None:
    """The verified segments an episode keeps: its in-memory solution, else the trajectories file
    it names beside `record_path`; None when it keeps none. InputError when they do not fit its plan."""
    from vilain_tamp.pipeline.solution import load_solution, read_solution

    solution: Solution | None
    try:
        if record.solution is not None:
            solution = read_solution(record.solution, source)
        elif record_path is not None:
            solution = load_solution(record_path, record.trajectories_file)
        else:
            return None
    except ValueError as error:
        raise InputError(str(error)) from None
    if solution is None:
        return None
    if [str(s) for s in solution.plan] != [str(s) for s in steps]:
        raise InputError(f"{source}: the stored trajectories are of another plan than the record's")
    return solution.segments


def execute_episode(record: EpisodeRecord, *, disturb: str | None = None, adaptive: bool = True, seed: int = 0,
                    video: str | None = None, fps: float = 10.0, source: str = "episode",
                    record_path: str | Path | None = None, benchmark: str | None = None) -> ExecutionRecord:
    """Execute the verified plan of an episode record in physics, with its stored trajectories when
    it keeps them; returns the ExecutionRecord (PlanNotRealised when a record without trajectories
    has a plan that cannot be realised again; InputError when the record has no verified plan)."""
    scene, steps, goal = plan_from_record(record, source, benchmark)
    segments = stored_segments(record, steps, record_path, source)
    return _execute(scene, steps, goal, record.seed, disturb, adaptive, seed, video, fps, source, segments)


def _execute(scene: Scene, steps: Sequence[PlanStep], goal: Sequence[Literal], plan_seed: int, disturb: str | None,
             adaptive: bool, seed: int, video: str | None, fps: float, source: str,
             segments: Sequence[Segment] | None = None) -> ExecutionRecord:
    """Execute `segments` (the stored solution), or realise the plan's motions again first
    (deterministic under the planning seed) when there are none."""
    from vilain_tamp.execution.disturb import parse_disturbances
    from vilain_tamp.execution.executor import ExecutionSettings, Executor
    from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan

    cache = KitchenCache()
    if segments is None:
        realised = realise_plan(steps, scene, TampBudget(seed=plan_seed), cache=cache, goal=goal)
        if not realised.success:
            raise PlanNotRealised(f"{source}: the plan could not be realised again: "
                                  f"{realised.feedback.summary if realised.feedback else 'no motion plan'}")
        steps, segments = realised.plan, realised.trajectories
    executor = Executor(scene, cache=cache)
    recorder = None
    if video:
        from vilain_tamp.execution.video import VideoRecorder

        recorder = VideoRecorder(executor.physics, fps)
        executor.frame_hook, executor.frame_period = recorder.hook, recorder.period
    settings = ExecutionSettings(adaptive=adaptive, seed=seed, disturb=parse_disturbances(disturb))
    record = executor.run(steps, segments, goal, settings)
    if recorder is not None and recorder.frames and video:
        record.video = str(recorder.write(video))
    return record
