"""Pictures of a verified plan: key frames (one per action) and animation frames.

The stored trajectories (`trajectories.json`, pipeline/solution.py) are replayed from the
scene's start state as the dense validation replays them: each segment's scene events are
applied (grasps, releases, slices appearing), then its arm moves along its waypoints. A frame
is taken at the end of every motion, and halfway along each long leg of a joint-space transit
(the sweeps), which is about one frame a stage; a key frame at the end of each action.
Frames are rendered without shadows at twice their size and scaled down (cheap anti-aliasing).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator, Sequence

import numpy as np
from PIL import Image

from vilain_tamp.motion.core import Segment
from vilain_tamp.pages.html import image_bytes
from vilain_tamp.pages.render import draw_labels, renderer_for
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.world.events import apply_events
from vilain_tamp.world.model.kitchen import KitchenModel, build_model
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState, initial_state

__all__ = ["Frame", "animation_frames", "key_frames", "plan_states", "write_key_frames"]

#: a transit leg whose largest joint change exceeds this (rad) gets frames inside it
LONG_LEG = 0.6


@dataclass(frozen=True, eq=False)
class Frame:
    """One picture of the plan: after which action (0: the start) and at which stage."""

    action: int
    step: str
    stage: str
    rgb: np.ndarray = field(repr=False)

    def png(self) -> bytes:
        return image_bytes(self.rgb, "PNG")

    def jpeg(self, quality: int = 80) -> bytes:
        return image_bytes(self.rgb, "JPEG", quality)


def _action_index(segment: Segment) -> int:
    """The plan position of a segment's action (`Segment.step`); 0 if it has none."""
    return segment.step or 0


def plan_states(start: WorldState, segments: Sequence[Segment], transit_samples: int = 1,
                ) -> Iterator[tuple[int, str, WorldState, bool]]:
    """(action, stage, state, ends the action) along the replayed plan, the start first.

    `transit_samples` extra states are taken inside each leg of a transit."""
    state = start
    yield 0, "start", state, False
    for index, segment in enumerate(segments):
        state = apply_events(state, segment.events) if segment.events else state
        action = _action_index(segment)
        last = index + 1 == len(segments) or _action_index(segments[index + 1]) != action
        stage = segment.stage_path[-1] if segment.stage_path else segment.kind
        if segment.waypoints and segment.robot:
            path = [np.asarray(q, float) for q in segment.waypoints]
            if segment.kind == "transit" and transit_samples > 0:
                for qa, qb in zip(path, path[1:]):
                    for k in range(1, transit_samples + 1 if np.max(np.abs(qb - qa)) > LONG_LEG else 1):
                        t = k / (transit_samples + 1)
                        yield action, stage, state.with_joints(segment.robot, (1 - t) * qa + t * qb), False
                    if qb is not path[-1]:
                        yield action, stage, state.with_joints(segment.robot, qb), False
            state = state.with_joints(segment.robot, path[-1])
            yield action, stage, state, last
        elif last:
            yield action, stage, state, True


def _model(scene: Scene, model: KitchenModel | None) -> tuple[KitchenModel, WorldState]:
    model = model or build_model(scene)
    return model, initial_state(model, scene)


def _render(model: KitchenModel, state: WorldState, size: Sequence[int], caption: str = "") -> np.ndarray:
    width, height = int(size[0]), int(size[1])
    renderer = renderer_for(model, (2 * width, 2 * height), shadows=False)
    picture = renderer.render(state)
    rgb = np.asarray(Image.fromarray(picture.rgb).reduce(2))  # a 2 x 2 box filter: cheap and smooth
    return draw_labels(rgb, [], caption) if caption else rgb


def _step_text(plan: Sequence[PlanStep], action: int) -> str:
    if not 1 <= action <= len(plan):
        return "start"
    step = plan[action - 1]
    return "(" + " ".join((step.action,) + tuple(step.args)) + ")"


def animation_frames(scene: Scene, plan: Sequence[PlanStep], segments: Sequence[Segment],
                     size: Sequence[int] = (480, 270), model: KitchenModel | None = None) -> list[Frame]:
    """About one frame per stage of the plan (see the module docstring), captioned by action."""
    model, start = _model(scene, model)
    frames = []
    for action, stage, state, _ in plan_states(start, segments):
        text = _step_text(plan, action)
        caption = f"{action}/{len(plan)} {text}" if action else "start"
        frames.append(Frame(action, text, stage, _render(model, state, size, caption)))
    return frames


def key_frames(scene: Scene, plan: Sequence[PlanStep], segments: Sequence[Segment],
               size: Sequence[int] = (640, 360), model: KitchenModel | None = None) -> list[Frame]:
    """The world at the end of each action, one frame per plan step."""
    model, start = _model(scene, model)
    frames = []
    for action, stage, state, ends in plan_states(start, segments, transit_samples=0):
        if ends and action:
            text = _step_text(plan, action)
            frames.append(Frame(action, text, stage, _render(model, state, size, f"after step {action}/{len(plan)}: {text}")))
    return frames


def write_key_frames(directory: str | Path, frames: Sequence[Frame]) -> list[Path]:
    """Write key frames as `keyframes/NN_<action>.png` under `directory`; returns the paths."""
    folder = Path(directory) / "keyframes"
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for frame in frames:
        words = frame.step.strip("()").split()
        name = "_".join(words)[:60] or "step"
        path = folder / f"{frame.action:02d}_{re.sub(r'[^A-Za-z0-9_.-]', '_', name)}.png"
        path.write_bytes(frame.png())
        written.append(path)
    return written
