"""A stored episode made ready to show: its model, shapes, frames and failed stages.

Everything the viewer draws is computed here, before any server starts, so a record that does
not read is a one-line InputError at the door and the server only looks things up. The episode
is named by its directory (`run --out DIR` writes DIR/episode.json) or by a record file (an
eval's `DIR/episodes/<key>.json`); the trajectories are the sidecar the record names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.episode import EpisodeRecord
from vilain_tamp.pipeline.solution import load_solution
from vilain_tamp.symbolic.plans import parse_plan_text
from vilain_tamp.viewer.failures import FailedStage, failed_stages
from vilain_tamp.viewer.geometry import BodyShapes, body_shapes
from vilain_tamp.viewer.snapshot import SnapshotFinder
from vilain_tamp.viewer.timeline import Poses, Timeline, build_timeline, poses_of
from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.model.kitchen import KitchenModel, build_model
from vilain_tamp.world.scene.reader import parse as parse_scene
from vilain_tamp.world.state import WorldState, initial_state

__all__ = ["ViewerEpisode", "load_episode", "record_path"]


def record_path(path: str | Path) -> Path:
    """The record file of an episode directory (DIR/episode.json) or the record file itself."""
    path = Path(path)
    if path.is_dir():
        path = path / "episode.json"
        if not path.is_file():
            raise InputError(f"{path.parent} holds no episode.json: give an episode directory "
                             "(`vilain-tamp run --out DIR`) or a record file (an eval's episodes/<key>.json)")
    elif not path.is_file():
        raise InputError(f"{path}: no such episode directory or record file")
    return path


@dataclass
class ViewerEpisode:
    """What the viewer shows of one episode."""

    source: Path
    record: EpisodeRecord
    model: KitchenModel
    shapes: list[BodyShapes]
    timeline: Timeline
    failures: list[FailedStage]
    failures_left_out: int
    start: WorldState
    note: str  # what the timeline holds, said in the panel ("no verified plan: the start scene only")
    finder: SnapshotFinder = field(repr=False)

    @property
    def name(self) -> str:
        """The episode's name: its directory for DIR/episode.json, else the record's file stem (an eval key)."""
        return self.source.parent.name if self.source.name == "episode.json" else self.source.stem

    def body_index(self, name: str) -> int | None:
        """Where a body sits in the pose arrays, or None when it is not drawn."""
        for index, shape in enumerate(self.shapes):
            if shape.name == name:
                return index
        return None

    def snapshot(self, failure: FailedStage) -> tuple[Poses, str, tuple[np.ndarray, ...]]:
        """The poses to show for a failed stage, where they come from, and its TCP targets with no IK
        (viewer/snapshot.py: the moment the record stores)."""
        found = self.finder.find(failure)
        writer, data = StateWriter(self.model), mujoco.MjData(self.model.mj)
        return poses_of(self.model, writer, data, found.state, self.timeline.bodies), found.where, found.targets


def load_episode(path: str | Path) -> ViewerEpisode:
    """Read an episode and compute everything the viewer shows; bad input is an InputError."""
    source = record_path(path)
    try:
        record = EpisodeRecord.read(source)
    except (OSError, ValueError, TypeError, KeyError) as error:
        message = error.strerror if isinstance(error, OSError) else error
        raise InputError(f"{source}: not an episode record ({message})") from None
    if not record.scene:
        raise InputError(f"{source}: the record holds no scene, so there is nothing to show")
    scene = parse_scene(record.scene, str(source))
    model = build_model(scene)
    shapes = body_shapes(model.mj)
    bodies = np.array([shape.body_id for shape in shapes], dtype=np.int64)
    start = initial_state(model, scene)
    try:
        solution = load_solution(source, record.trajectories_file)
        if solution is not None:
            timeline = build_timeline(model, start, solution.plan, solution.segments, bodies)
            note = f"the verified plan: {len(solution.plan)} actions, {len(timeline.stages)} stages"
        else:
            plan = parse_plan_text("\n".join(record.plan)).steps if record.plan else []
            timeline = build_timeline(model, start, plan, [], bodies)
            note = ("no verified plan: the start scene only" if not record.plan
                    else "the record names no trajectories file: the start scene only")
        finder = SnapshotFinder(model, start, record, timeline.action_states)
    except (ValueError, KeyError) as error:  # a trajectories file or a stored moment is input too (a hand edit, another scene)
        raise InputError(f"{source}: {error.args[0] if isinstance(error, KeyError) and error.args else error}") from None
    failures, left_out = failed_stages(record.attempts)
    return ViewerEpisode(source, record, model, shapes, timeline, failures, left_out, start, note, finder)
