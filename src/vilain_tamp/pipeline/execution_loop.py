"""Task-level correction after execution (paper Section V-D): when the motions of a segment cannot
be replanned from the observed state, the failure goes back to the corrective loop.

The world as last observed becomes a scene (perception/observed_scene.py), and a new episode is
run from the same instruction on it: the interpreter sees the world anew (its objects and facts
are the observed ones) and Algorithm 1 corrects what the motion level refuses, within what is left
of the episode's N_CP budget. Each correction is a record of its own; the caller executes its plan.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Callable, Sequence

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.execution.records import ExecutionRecord
from vilain_tamp.perception.observed_scene import NoSceneForm, observed_scene
from vilain_tamp.pipeline.episode import EpisodeRecord, EpisodeSpec
from vilain_tamp.pipeline.methods import MethodSettings, render_observation_png, run_with
from vilain_tamp.tamp.solve import TampBudget
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState

__all__ = ["Correction", "ExecutionRound", "corrections_left", "needs_task_correction", "correct_after_execution",
           "execute_with_correction", "rounds_document"]

#: the execution failures the task level may answer: the motion level found no plan from the
#: world as observed (an effect the world contradicts after the fact is reported, not corrected)
CORRECTABLE = frozenset({FailureKind.REPLAN_FAILED})


@dataclass
class Correction:
    """One round of task-level correction after an execution failure."""

    after_step: int  # the plan step execution halted at
    cause: str  # the execution failure, in words
    record: EpisodeRecord | None  # the new episode on the observed world (None: none was run)
    note: str  # what was done, or why nothing could be

    def to_dict(self) -> dict[str, Any]:
        return {"after_step": self.after_step, "cause": self.cause, "note": self.note,
                "record": self.record.to_dict() if self.record is not None else None}


def needs_task_correction(execution: ExecutionRecord) -> bool:
    """Whether the execution ended in a failure the corrective loop may answer."""
    return not execution.success and bool(execution.failures) and execution.failures[0].reason in CORRECTABLE


def corrections_left(record: EpisodeRecord, max_cp: int, used: int = 0) -> int:
    """What is left of the episode's N_CP budget: its revisions so far and `used` by corrections."""
    return max(0, max_cp - (len(record.attempts) - 1) - used)


def correct_after_execution(spec: EpisodeSpec, settings: MethodSettings, execution: ExecutionRecord, scene: Scene,
                            observed: WorldState, budget_left: int, *, seed: int,
                            budget: TampBudget | None = None) -> Correction:
    """A new episode from the instruction on the world as observed, with `budget_left` revisions
    (its first attempt is one of them)."""
    failure = execution.failures[0]
    cause = failure.message()
    if budget_left <= 0:
        return Correction(failure.position, cause, None, "no corrective round is left of the episode's N_CP budget")
    try:
        world = observed_scene(scene, observed)
    except NoSceneForm as why:
        return Correction(failure.position, cause, None, f"the observed world cannot be planned from: {why}")
    image = render_observation_png(world) if settings.needs_model() else None
    source = f"{spec.scene_source or scene.name}, as observed after step {failure.position}"
    # the world as observed now, not the problem's photo: the model is shown its render
    again = replace(spec, scene=world, ground_truth=None, scene_source=source, photo=None)
    record = run_with(replace(settings, observation="render"), again, max_cp=budget_left - 1, seed=seed, budget=budget, image_png=image,
                      image_source="render")
    verdict = "found a verified plan" if record.success else "found no verified plan"
    return Correction(failure.position, cause, record,
                      f"planned again on the world as observed after step {failure.position}: {verdict} in "
                      f"{len(record.attempts)} attempt(s)")


@dataclass
class ExecutionRound:
    """One execution of a verified plan, and the correction it led to (None: none was needed)."""

    execution: ExecutionRecord
    correction: Correction | None = None

    def to_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = {"execution": self.execution.to_dict()}
        if self.correction is not None:
            data["correction"] = self.correction.to_dict()
        return data


def rounds_document(rounds: Sequence[ExecutionRound]) -> dict[str, Any]:
    """The rounds as JSON: `run --out DIR`'s DIR/execution.json, and the "execution" of `run --json`."""
    return {"rounds": [r.to_dict() for r in rounds]}


def execute_with_correction(spec: EpisodeSpec, settings: MethodSettings, record: EpisodeRecord, *, max_cp: int,
                            seed: int, budget: TampBudget | None = None, disturb: str | None = None,
                            adaptive: bool = True, video: str | None = None, source: str = "episode",
                            on_round: Callable[[ExecutionRound], None] | None = None) -> list[ExecutionRound]:
    """Execute the episode's verified plan; when adaptive execution finds no motion plan from the
    observed world, plan again on that world within what is left of `max_cp` and execute the new
    plan, and so on. The disturbances and the video belong to the first execution (the world they
    act on); `on_round` sees each round as it ends. PlanNotRealised from the first execution passes."""
    from vilain_tamp.pipeline.execute_episode import execute_episode
    from vilain_tamp.world.scene.reader import parse as parse_scene

    rounds: list[ExecutionRound] = []
    used, current = 0, record
    while True:
        first = not rounds
        execution = execute_episode(current, disturb=disturb if first else None, adaptive=adaptive, seed=seed,
                                    video=video if first else None, source=source)
        this = ExecutionRound(execution)
        rounds.append(this)
        if adaptive and needs_task_correction(execution):
            this.correction = correct_after_execution(spec, settings, execution, parse_scene(current.scene, source),
                                                      execution.final_belief, corrections_left(record, max_cp, used),
                                                      seed=seed, budget=budget)
        if on_round is not None:
            on_round(this)
        corrected = this.correction.record if this.correction is not None else None
        if corrected is None or not corrected.success:
            return rounds
        used += len(corrected.attempts)
        current = corrected
