"""`vilain-tamp dataset generate`: sampled problems in the benchmark layout, each labelled by planning.

Problem i (from 1) draws from `numpy.random.default_rng([seed, i])`: a spec (sample.py),
turned into a scene by the builder's own `build.scene_for`; when the scene reader refuses the draw
(things interpenetrate), or the instruction reader does not read a drawn wording to its goal
(words.misread), it draws again, up to `ATTEMPTS` times, then skips the problem with a note.
Every problem is drawn first, in the parent; then they are labelled in worker processes
(pool.py: ground truth by `build.ground_truth`, label by planning it, label.py)
and written in order. Each problem gets, besides the builder's files, `generated.json`
(parameters, seed, attempt, layout, traps, label, reason) and, on request, `observation.png`.
OUT/generate_report_<task>.json lists problems and skips (one per task, so several tasks can share
an OUT). Nothing time-dependent is written, and nothing depends on the number of workers, so the
same seed gives the same files byte for byte, as long as no labelling search meets its wall-clock
budget (10 s of motion planning; the labels' searches finish in a few seconds on a quiet machine,
but one near the limit on an overloaded one could end otherwise).
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import replace
from pathlib import Path
from typing import Callable

import numpy as np

from vilain_tamp.curation.build import scene_for
from vilain_tamp.curation.generate.label import LABELS, MAX_CP
from vilain_tamp.curation.generate.params import Params, check_params
from vilain_tamp.curation.generate.pool import LabelJob, Labelled, label_all
from vilain_tamp.curation.generate.sample import Drawn, sample_spec
from vilain_tamp.curation.generate.words import misread
from vilain_tamp.errors import InputError
from vilain_tamp.tamp.solve import TampBudget
from vilain_tamp.workers import default_workers
from vilain_tamp.world.scene.io import dumps
from vilain_tamp.world.scene.types import Scene, SceneError

__all__ = ["ATTEMPTS", "budget_for", "check_params", "draw", "generate"]

ATTEMPTS = 5
REPORT_NAME = "generate_report_{task}.json"


def report_name(task: str) -> str:
    """The file under OUT that reports the generation of `task`."""
    return REPORT_NAME.format(task=task)
GENERATED_NAME = "generated.json"
OBSERVATION_NAME = "observation.png"
GENERATOR = "vilain-tamp dataset generate"


def _json(data: object) -> str:
    return json.dumps(data, indent=2) + "\n"


def budget_for(params: Params) -> TampBudget:
    """The modest TAMP budget a generated problem is labelled with (each TAMP call's): counted
    (`params.motion_queries`), with `params.motion_s` only as the wall-clock safety limit."""
    return TampBudget(task_time_limit_s=10.0, motion_time_s=params.motion_s, seed=params.seed % (2 ** 32),
                      motion_queries=params.motion_queries)


def draw(params: Params, number: int) -> tuple[Drawn, Scene, int] | tuple[None, list[str], int]:
    """The draw and scene of problem `number`, or None with the refusals after ATTEMPTS draws."""
    rng = np.random.default_rng([params.seed, number])
    notes: list[str] = []
    for attempt in range(1, ATTEMPTS + 1):
        drawn = sample_spec(params.task, number, rng, params)
        if drawn is None:
            notes.append(f"attempt {attempt}: a food or a box had no room, or a trap could not be built")
            continue
        try:
            scene = scene_for(drawn.spec)
        except SceneError as error:
            notes.append(f"attempt {attempt}: {error}")
            continue
        wrong = misread(drawn.spec.instructions, scene, drawn.spec.goal)
        if wrong is not None:  # a generated instruction must read to its goal
            notes.append(f"attempt {attempt}: {wrong}")
            continue
        return drawn, scene, attempt
    return None, notes, ATTEMPTS


def _instruction(drawn: Drawn, done: Labelled) -> dict:
    spec, label = drawn.spec, done.label
    data = {"task": spec.task, "problem": spec.number, "instruction": spec.instructions[0],
            "paraphrases": list(spec.instructions[1:]), "robots": list(done.robots) if done.robots else None,
            "traps": list(spec.traps), "feasible": label.label != "infeasible", "label": label.label}
    if label.corrections:
        data["ground_truth_needs_correction"] = list(label.corrections)
    if label.label == "infeasible":
        data["infeasible"] = label.reason
    return data


def write_problem_files(drawn: Drawn, scene: Scene, done: Labelled, meta: dict, directory: Path) -> None:
    """The builder's four files (instruction.json in its format, plus the label), generated.json and,
    when rendered, observation.png."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "scene.json").write_text(dumps(scene), encoding="utf-8")
    (directory / "problem.pddl").write_text(done.problem_text, encoding="utf-8")
    (directory / "instruction.json").write_text(_json(_instruction(drawn, done)), encoding="utf-8")
    (directory / GENERATED_NAME).write_text(_json(meta), encoding="utf-8")
    if done.boxes is not None:
        from vilain_tamp.world.camera import save_boxes

        save_boxes(done.boxes, directory / "boxes.json")
    if done.observation_png is not None:
        (directory / OBSERVATION_NAME).write_bytes(done.observation_png)


def generate(params: Params, out: str | Path, render: bool = True, log: Callable[[dict], None] | None = None,
             workers: int | None = None) -> dict:
    """Write `params.n` problems (fewer if some are skipped) under OUT/<task>/; returns the report.
    `workers`: processes labelling at once (default: the CPUs available); the files do not depend on it."""
    check_params(params)
    if workers is not None and workers < 1:
        raise InputError(f"--workers must be at least 1, got {workers}")
    out = Path(out)
    folder = out / params.task
    if folder.exists() and any(folder.iterdir()):
        raise InputError(f"{folder} already has problems; choose an empty --out")
    budget = budget_for(params)
    report: dict = {"generator": GENERATOR, "parameters": params.to_dict(),
                    "budget": {"task_time_limit_s": budget.task_time_limit_s, "motion_time_s": budget.motion_time_s,
                               "motion_queries": budget.motion_queries, "seed": budget.seed, "max_cp": MAX_CP},
                    "labels": {}, "problems": [], "skipped": []}
    drawn_problems: list[tuple[Drawn, Scene, int, int]] = []  # drawn, scene, draw index, attempt
    for index in range(1, params.n + 1):
        drawn, scene_or_notes, attempt = draw(params, index)
        if drawn is None or isinstance(scene_or_notes, list):  # (one is None when the other is a list)
            report["skipped"].append({"draw": index, "note": f"the scene reader refused {ATTEMPTS} draws",
                                      "refusals": scene_or_notes})
            continue
        scene = scene_or_notes
        number = len(drawn_problems) + 1
        if drawn.spec.number != number:  # an earlier draw was skipped: number the problems without gaps
            drawn = replace(drawn, spec=replace(drawn.spec, number=number))
            scene = scene_for(drawn.spec)
        drawn_problems.append((drawn, scene, index, attempt))
    jobs = [LabelJob(drawn.spec.number, drawn.spec, budget, render, params.observation) for drawn, _, _, _ in drawn_problems]
    labels: Counter = Counter()
    for done, (drawn, scene, index, attempt) in zip(label_all(jobs, workers or default_workers()), drawn_problems):
        meta = {"generator": GENERATOR, "parameters": params.to_dict(), "draw": index, "rng_seed": [params.seed, index],
                "attempt": attempt, "budget": report["budget"], **drawn.to_dict(),
                "robots": list(done.robots) if done.robots else None, **done.label.to_dict()}
        number = drawn.spec.number
        write_problem_files(drawn, scene, done, meta, folder / f"{number:02d}")
        labels[done.label.label] += 1
        row = {"id": f"{params.task}/{number:02d}", "draw": index, "label": done.label.label,
               "traps": [name for name, _ in drawn.traps], "reason": done.label.reason}
        report["problems"].append(row)
        if log:
            log({**row, "seconds": round(done.seconds, 1)})
    report["labels"] = {name: labels[name] for name in LABELS}
    out.mkdir(parents=True, exist_ok=True)
    (out / report_name(params.task)).write_text(_json(report), encoding="utf-8")
    return report
