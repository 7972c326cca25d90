"""Labelling drawn problems in worker processes, handing the results back in problem order.

Labelling is what costs (TAMP runs); drawing is cheap and stays in the parent, so the problems do
not depend on the number of workers. Each problem is labelled in a fresh child process
(`max_tasks_per_child=1`, started by a fork server that has only imported the code, or by spawn),
as evaluation/runner.py runs episodes: no OMPL state, MuJoCo model or planner cache carries over
from one problem to the next, so a label is the same whichever worker made it and whatever it
made before. The parent is the only writer; it receives the results in the order of the problems.
"""

from __future__ import annotations

import io
import time
from concurrent.futures import Future, as_completed
from dataclasses import dataclass
from typing import Iterator

from vilain_tamp.benchmark.spec import ProblemSpec
from vilain_tamp.curation.build import scene_for
from vilain_tamp.curation.generate.label import Label, label_spec
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.problem.writer import write_problem
from vilain_tamp.tamp.solve import TampBudget
from vilain_tamp.workers import fresh_process_pool, stop_pool

try:  # warm import only (the fork server preloads this module): no OMPL state is created here
    from ompl import base as _ob, geometric as _og, util as _ou  # noqa: F401
except ImportError:  # pragma: no cover - ompl is a hard dependency
    pass

WORKER_MODULE = "vilain_tamp.curation.generate.pool"


@dataclass(frozen=True)
class LabelJob:
    """One drawn problem to label (and render)."""

    number: int
    spec: ProblemSpec
    budget: TampBudget
    render: bool = True
    observation: bool = False


@dataclass(frozen=True)
class Labelled:
    """A labelled problem: its ground truth as written, the arms it allows, its label, its boxes."""

    number: int
    problem_text: str
    robots: tuple[str, ...] | None
    label: Label
    boxes: list[tuple[str, list[float]]] | None = None
    observation_png: bytes | None = None
    seconds: float = 0.0  # how long labelling took (for the log only: it is never written)


def label_job(job: LabelJob) -> Labelled:
    """Label one problem by planning it; render its boxes (and image) when asked."""
    began = time.perf_counter()
    scene = scene_for(job.spec)
    problem, robots, label = label_spec(load_domain(), job.spec, scene, job.budget)
    boxes = png = None
    if job.render or job.observation:
        from vilain_tamp.world.camera import render
        from vilain_tamp.world.model.kitchen import build_model
        from vilain_tamp.world.state import initial_state

        model = build_model(scene)
        frame = render(model, initial_state(model, scene))
        boxes = [(name, [float(v) for v in box]) for name, box in frame.boxes]
        if job.observation:
            from PIL import Image

            buffer = io.BytesIO()
            Image.fromarray(frame.rgb).save(buffer, format="PNG")
            png = buffer.getvalue()
    return Labelled(job.number, write_problem(problem), robots, label, boxes if job.render else None, png,
                    time.perf_counter() - began)


def label_all(jobs: list[LabelJob], workers: int) -> Iterator[Labelled]:
    """Label every job in `workers` processes; yields the results in the jobs' order."""
    if not jobs:
        return
    pool = fresh_process_pool(workers, len(jobs), WORKER_MODULE)
    try:
        futures: dict[Future, int] = {pool.submit(label_job, job): i for i, job in enumerate(jobs)}
        done: dict[int, Labelled] = {}
        following = 0
        for future in as_completed(futures):
            index = futures[future]
            try:
                done[index] = future.result()
            except Exception as error:  # the worker died or labelling raised: a bug, named by its problem
                raise RuntimeError(f"labelling problem {jobs[index].number} failed: {type(error).__name__}: {error}") from error
            while following in done:
                yield done.pop(following)
                following += 1
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown(wait=True)
