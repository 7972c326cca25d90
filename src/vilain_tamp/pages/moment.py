"""The world at the moment of a motion failure, recovered by planning the plan again up to it.

A failure record says which stage failed, with which arm, objects and pair, and (since the
stages put them in `details`) the configuration or target pose of the moment; it does not
carry the rest of the world (where the earlier actions left the foods, what the other arm
holds). Planning is deterministic under the episode's seed, so the plan's steps up to and
including the failed one are planned again with the same seed: the search meets the same
failures, and its stage tree says what each stage started from (the last outcome of the stage
before it). Only a page or `--out` asks for this, and it costs about one motion-planning call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from vilain_tamp.contract.budgets import WALL_CLOCK_LIMIT_S
from vilain_tamp.motion.actions import build_plan
from vilain_tamp.motion.containers import ActionContainer, Serial, StepRef
from vilain_tamp.motion.core import InterfaceState, Stage
from vilain_tamp.motion.planning import plan_stages
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState, initial_state

__all__ = ["Replanned", "replan_to_failure", "stage_input", "decisive_stages"]


@dataclass
class Replanned:
    """The stage tree of the plan planned again up to its failed step."""

    world: MotionWorld
    start: WorldState
    root: Stage
    action: ActionContainer | None  # the failed step's container, None when the search diverged
    note: str = ""  # why the moment could not be recovered, or what differs from the record


def replan_to_failure(scene: Scene, steps: Sequence[PlanStep], failed_step: int, seed: int,
                      motion_time_s: float = WALL_CLOCK_LIMIT_S, world: MotionWorld | None = None) -> Replanned:
    """Plan steps 1..failed_step again in `scene` with `seed` (no dense replay: it fails anyway), with
    the default counted budgets; `motion_time_s` is the wall-clock safety limit."""
    world = world or MotionWorld(build_model(scene))
    start = initial_state(world.model, scene)
    refs = [StepRef(i + 1, s.action.lower(), tuple(a.lower() for a in s.args)) for i, s in enumerate(steps[:failed_step])]
    root = build_plan(refs, world, start)
    result = plan_stages(root, InterfaceState(start), wall_clock_limit_s=motion_time_s, meter=world.queries, seed=seed)
    action = root.children[-1] if root.children else None
    if result.success or action is None or not isinstance(action, ActionContainer):
        return Replanned(world, start, root, None, f"planned again, step {failed_step} did not fail: the moment is lost")
    if not action.calls or action.solutions:
        return Replanned(world, start, root, None, f"planned again, the search did not reach step {failed_step}")
    return Replanned(world, start, root, action)


def stage_input(stage: Stage, start: WorldState) -> WorldState:
    """The world the stage was last asked to extend: the last outcome of the stage before it in
    its serial parent, else what its parent started from (alternatives share their input)."""
    parent = stage.parent
    if parent is None:
        return start
    if isinstance(parent, Serial):
        index = parent.children.index(stage)
        for earlier in reversed(parent.children[:index]):
            if earlier.solutions:
                return earlier.solutions[-1].state.world
            break
    return stage_input(parent, start)


def _completely_failed(stage: Stage) -> bool:
    return not stage.solutions and (bool(stage.failures) or any(_completely_failed(c) for c in stage.children))


def decisive_stages(action: Stage) -> list[Stage]:
    """The stages whose failures the feedback's summary shows: failed completely, under
    ancestors that failed completely too (a fallback that failed inside a transit that found a
    path does not explain the action's failure)."""
    out: list[Stage] = []

    def walk(stage: Stage) -> None:
        if stage.failures:
            out.append(stage)
        for child in stage.children:
            if _completely_failed(child):
                walk(child)

    walk(action)
    return out
