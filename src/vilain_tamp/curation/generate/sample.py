"""Sampling one generated problem as a `ProblemSpec`: foods, where they stand, the goal, the words.

Everything is drawn from one seeded numpy `Generator`, so the same generator state gives the same
spec. The task's sampler (tasks.py, with its traps from traps.py) decides the
layout, the foods, the targets and the traps; draft.py stands the foods on their supports
and the distractor boxes on free parts of the table; words.py words the goal (from the
phrasing corpus, against where the foods stand). Whether two
things interpenetrate is left to the scene reader (the caller retries).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vilain_tamp.benchmark.spec import ProblemSpec
from vilain_tamp.curation.generate.draft import Draft, draw_boxes, place_foods
from vilain_tamp.curation.generate.params import GENERATED_TASKS, Params
from vilain_tamp.curation.generate.tasks import SAMPLERS
from vilain_tamp.curation.generate.words import words_for

__all__ = ["GENERATED_TASKS", "Params", "Drawn", "sample_spec", "goal_and_words"]


@dataclass(frozen=True)
class Drawn:
    """A sampled problem: its spec, and what generated.json says of how it was drawn."""

    spec: ProblemSpec
    layout: str
    #: the traps built into it: (trap, how)
    traps: tuple[tuple[str, str], ...] = ()

    def to_dict(self) -> dict:
        return {"layout": self.layout, "traps": [{"trap": name, "how": how} for name, how in self.traps]}


def goal_and_words(rng: np.random.Generator, draft: Draft, foods: tuple) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The goal literals (as spec.py writes them) and the instruction with two paraphrases."""
    food = draft.goal_foods[0]
    if draft.task == "slice_food":
        goal: tuple[str, ...] = (f"(isSliced {food})",)
    elif draft.task == "slice_and_serve":
        pairs = [(f, draft.targets[f]) for f in draft.goal_foods]
        if draft.together:
            target = pairs[0][1]
            goal = tuple(f"(isSliced {f})" for f, _ in pairs) + tuple(f"(Served {f} {target})" for f, _ in pairs)
        else:
            goal = tuple(g for f, t in pairs for g in (f"(isSliced {f})", f"(Served {f} {t})"))
    else:
        goal = (f"(At {food} {draft.targets[food]})",)
    return goal, words_for(rng, goal, dict(draft.locations), foods)


def sample_spec(task: str, number: int, rng: np.random.Generator, params: Params) -> Drawn | None:
    """One problem of `task` (None when the draw leaves a food or a box no room, or a trap cannot be
    built; the caller draws again)."""
    if task not in SAMPLERS:
        raise ValueError(f"cannot generate task '{task}' (only {', '.join(GENERATED_TASKS)})")
    draft = SAMPLERS[task](rng, task, params)
    if draft is None:
        return None
    foods = place_foods(rng, draft)
    if foods is None:
        return None
    boxes = draw_boxes(rng, params.distractors, draft.obstacles)
    if boxes is None:
        return None
    goal, instructions = goal_and_words(rng, draft, foods)
    notes = (f"generated ({draft.layout} layout)",) + tuple(draft.notes) + (("distractor boxes",) if boxes else ())
    spec = ProblemSpec(task, number, foods, dict(draft.locations), goal, instructions,
                       robots=("?",) if task == "pick_obstacle_single" else None, traps=notes,
                       obstacles=tuple(draft.obstacles) + tuple(boxes), homes=dict(draft.homes), sizes=dict(draft.sizes))
    return Drawn(spec, draft.layout, tuple(draft.applied))
