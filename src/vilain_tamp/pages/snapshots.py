"""Failure snapshots: a picture of the moment each geometric failure happened.

A motion failure's feedback stores, for each stage its summary shows, the world that stage
started from (`Feedback.moments`, written where the feedback is built: motion/feedback.py);
each such stage's failures, grouped by kind, become one picture of that world: the arm in the
colliding or last reached configuration with the colliding pair tinted and dots where it
touches, or see-through ghosts of the gripper (and what it holds) at the target poses that have
no IK; the arm, the objects and the pair are labelled, and the frame is cropped around them. The
feedback's reason comes first. Everything is drawn from the record: nothing is planned again,
and a record written before moments were stored says so in a note. Nothing renders unless asked.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from PIL import Image

from vilain_tamp.contract.failures import Failure, FailureKind
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.pages.html import image_bytes
from vilain_tamp.pages.render import GHOST_RGBA, HIT_RGBA, OTHER_HIT_RGBA, Ghost, crop_box, draw_labels, renderer_for
from vilain_tamp.world.model.kitchen import KitchenModel, build_model
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import inverse
from vilain_tamp.world.scene.fields import triple
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState

__all__ = ["GEOMETRIC_KINDS", "PREDATES_MOMENTS", "Snapshot", "Snapshots", "failure_snapshots", "write_snapshots"]

#: failure kinds with a geometric cause a picture can show
GEOMETRIC_KINDS = (FailureKind.NO_IK, FailureKind.COLLISION, FailureKind.CARTESIAN_INCOMPLETE, FailureKind.NO_PATH,
                   FailureKind.SKILL_POSE_INFEASIBLE, FailureKind.STATE_MISMATCH, FailureKind.DOES_NOT_FIT,
                   FailureKind.NO_PLACE_POSE, FailureKind.NO_GRASP)
#: the kinds whose picture shows the gripper's ghosts at the target poses it did not reach
_GHOSTED_KINDS = (FailureKind.NO_IK, FailureKind.CARTESIAN_INCOMPLETE)
#: the kinds whose picture tints the objects the failure names
_FOCUSED_KINDS = (FailureKind.STATE_MISMATCH, FailureKind.DOES_NOT_FIT, FailureKind.NO_PLACE_POSE, FailureKind.NO_GRASP)
#: the note of a motion failure whose record holds no moments (written before they were stored)
PREDATES_MOMENTS = "no snapshots: this record predates stored failure moments"
RENDER_SIZE = (1280, 720)  # rendered, then cropped and scaled down to the snapshot's size
MAX_GHOSTS = 8
FOCUS_RGBA = (1.0, 0.85, 0.0, 0.6)
WHITE, YELLOW, RED, CYAN = (255, 255, 255), (255, 220, 60), (255, 90, 80), (90, 210, 255)


@dataclass(frozen=True, eq=False)
class Snapshot:
    """One picture of a failure group: `count` failures of one kind in one stage."""

    step: int
    action: str
    stage: str
    kind: FailureKind
    robot: str | None
    count: int
    comment: str
    caption: str
    reason: bool
    rgb: np.ndarray = field(repr=False)
    labels: tuple[str, ...] = ()

    def png(self) -> bytes:
        return image_bytes(self.rgb, "PNG")

    def jpeg(self, quality: int = 85) -> bytes:
        return image_bytes(self.rgb, "JPEG", quality)

    def file_name(self, index: int) -> str:
        return f"snapshot_{index:02d}_step{self.step}_{self.kind}.png"

    def to_dict(self) -> dict[str, Any]:
        return {"step": self.step, "action": self.action, "stage": self.stage, "kind": self.kind.value, "robot": self.robot,
                "count": self.count, "comment": self.comment, "caption": self.caption, "reason": self.reason,
                "labels": list(self.labels)}


@dataclass
class Snapshots:
    """The snapshots of one feedback, and a note when they could not (all) be drawn."""

    items: list[Snapshot]
    note: str = ""


@dataclass(frozen=True)
class _Group:
    """The failures of one kind in one decisive stage, and the stored world that stage started from."""

    stage: str
    kind: FailureKind
    moment: int
    failures: tuple[Failure, ...]
    reason: bool = False


def failure_snapshots(scene: Scene, feedback: Feedback | None, *, size: Sequence[int] = (640, 360), limit: int = 6,
                      model: KitchenModel | None = None) -> Snapshots:
    """Pictures of the geometric failures behind a motion feedback, drawn from its stored moments
    (empty for any other feedback). `model` (the kitchen of `scene`) may be shared by the calls
    of one page; a moment that does not fit it is a ValueError."""
    if feedback is None or feedback.source is not FeedbackSource.MOTION or feedback.failed_step is None:
        return Snapshots([])
    if feedback.kind is not FeedbackKind.MOTION_FAILURE or not any(f.kind in GEOMETRIC_KINDS for f in feedback.failures):
        return Snapshots([])  # the dense replay's violations (VALIDATION) store no moment
    if feedback.moments is None:
        return Snapshots([], PREDATES_MOMENTS)
    model = model or build_model(scene)
    worlds: dict[int, WorldState] = {}
    items = []
    for group in _groups(feedback)[:limit]:
        if group.moment not in worlds:
            worlds[group.moment] = WorldState.from_snapshot(feedback.moments[group.moment], model,
                                                            f"feedback.moments[{group.moment}]")
        items.append(_picture(worlds[group.moment], group, feedback.failed_step, _step_text(feedback), size))
    return Snapshots(items)


def _step_text(feedback: Feedback) -> str:
    """The failed step as text, "serve_food a_bot carrot cutting_board plate2" (the feedback
    names its action, its arm and its other arguments)."""
    robot = feedback.step_robot or feedback.robot
    return " ".join([feedback.failed_action or "", *([str(robot)] if robot else []), *feedback.objects]).lower()


def _groups(feedback: Feedback) -> list[_Group]:
    """One group per decisive stage (its failures name a stored moment) and geometric kind, in
    the summary's order; the first group of the reason's kind first, as "the reason"."""
    found: dict[tuple[str, FailureKind, int], list[Failure]] = {}
    for failure in feedback.failures:
        if failure.moment is not None and failure.kind in GEOMETRIC_KINDS:
            found.setdefault(("/".join(failure.stage_path), failure.kind, failure.moment), []).append(failure)
    groups = [_Group(stage, kind, moment, tuple(failures)) for (stage, kind, moment), failures in found.items()]
    first = next((g for g in groups if g.kind is feedback.reason), None)
    if first is None:
        return groups
    return [_Group(first.stage, first.kind, first.moment, first.failures, True)] + [g for g in groups if g is not first]


def _chosen(failures: list[Failure]) -> Failure:
    """The failure a group's picture shows: of collisions, one with the most frequent first pair."""
    hits = [f for f in failures if f.collisions]
    if not hits:
        return failures[0]
    top = Counter(f.collisions[0] for f in hits).most_common(1)[0][0]
    return next(f for f in hits if f.collisions[0] == top)


def _kind_text(kind: FailureKind, robot: str, failure: Failure, poses: int, ghosts: int) -> str:
    if kind is FailureKind.NO_IK:
        shown = f", {ghosts} shown" if ghosts < poses else ""
        return f"{robot} has no IK at {poses} target pose{'s' if poses != 1 else ''} (blue ghosts{shown})"
    if failure.collisions:
        a, b = failure.collisions[0]
        more = f" (+{len(failure.collisions) - 1} pairs)" if len(failure.collisions) > 1 else ""
        what = "straight move blocked" if kind is FailureKind.CARTESIAN_INCOMPLETE else kind.value.replace("_", " ")
        return f"{robot}: {what}: {a} hits {b}{more}"
    if kind is FailureKind.CARTESIAN_INCOMPLETE:
        return f"{robot}: straight move stopped part-way (ghost: its goal)"
    if kind is FailureKind.NO_PATH:
        return f"{robot}: no collision-free path (ghost: the goal)"
    return failure.comment


def _held_bodies(state: WorldState, robot: str) -> tuple[str, ...]:
    return state.model.gripper_links(robot) + state.held_by(robot)


def _ghost(state: WorldState, robot: str, target: Any) -> Ghost | None:
    T = np.asarray(target, float)
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        return None
    return Ghost(_held_bodies(state, robot), T @ inverse(state.tcp_pose(robot)), GHOST_RGBA)


def _targets(failures: list[Failure]) -> list[np.ndarray]:
    """The distinct target poses of the failures, in order."""
    seen, out = set(), []
    for failure in failures:
        T = failure.target_tcp
        if T is None:
            continue
        key = tuple(np.round(np.asarray(T, float)[:3].ravel(), 3))
        if key not in seen:
            seen.add(key)
            out.append(np.asarray(T, float))
    return out


def _present_name(state: WorldState, name: str) -> str | None:
    """The body showing `name` now: itself, or its slices once it was cut; None if absent."""
    model = state.model
    if name in model.objects:
        if state.is_present(name):
            return name
        slices = slices_name(name)
        return slices if slices in model.objects and state.is_present(slices) else None
    return name if model.has_body(name) else None


Tag = tuple[str, tuple[float, float, float], tuple[int, int, int]]


@dataclass
class _Moment:
    """What one snapshot draws: the world, ghosts, tinted bodies, contact dots, tags, focus."""

    state: WorldState
    ghosts: list[Ghost] = field(default_factory=list)
    tints: dict[str, tuple] = field(default_factory=dict)
    markers: list[tuple[tuple[float, float, float], tuple]] = field(default_factory=list)
    tags: list[Tag] = field(default_factory=list)
    focus: list[tuple[float, float, float]] = field(default_factory=list)


def _moment(state: WorldState, robot: str | None, kind: FailureKind, failure: Failure, targets: list[np.ndarray],
            renderer: Any) -> _Moment:
    """Compose the picture of one failure in the world its stage started from."""
    moment = _Moment(state)
    if robot and kind in _GHOSTED_KINDS:
        moment.ghosts += [g for g in (_ghost(state, robot, T) for T in targets[:MAX_GHOSTS]) if g is not None]
    goal_q = failure.goal_q
    if robot and kind is FailureKind.NO_PATH and goal_q is not None:
        ghost = _ghost(state, robot, state.model.kinematics(robot).fk(np.asarray(goal_q, float)))
        moment.ghosts += [ghost] if ghost is not None else []
    for pair in failure.collisions:
        for body in pair:
            owned = robot is not None and state.model.owner(body) == robot
            moment.tints.setdefault(body, HIT_RGBA if owned else OTHER_HIT_RGBA)
    if failure.collisions:
        moment.markers = [(p, HIT_RGBA) for p in renderer.contacts(state, failure.collisions)[:40]]
    if robot:
        moment.tags.append((robot, triple(tuple(float(v) for v in state.tcp_pose(robot)[:3, 3])), WHITE))
    named = list(failure.objects) + [name for name in (failure.mismatch.object if failure.mismatch else None,
                                                       failure.fit.location if failure.fit else None) if name]
    for name in dict.fromkeys(named):
        shown = _present_name(state, name)
        position = renderer.body_position(state, shown) if shown else None
        if shown and position is not None:
            moment.tags.append((shown if shown == name else f"{name} ({shown})", position, YELLOW))
            if kind in _FOCUSED_KINDS:
                moment.tints.setdefault(shown, FOCUS_RGBA)
    for body in dict.fromkeys(b for pair in failure.collisions[:3] for b in pair):
        position = renderer.body_position(state, body)
        if position is not None and not any(text == body for text, _, _ in moment.tags):
            moment.tags.append((body, position, RED))
    tips = ([triple(tuple(float(v) for v in (g.delta @ state.tcp_pose(robot))[:3, 3])) for g in moment.ghosts]
            if robot else [])
    if tips:
        moment.tags.append(("target, no IK" if kind is FailureKind.NO_IK else "goal", tips[0], CYAN))
    moment.focus = [p for _, p, _ in moment.tags] + tips + [p for p, _ in moment.markers]
    if robot:  # the elbow too, so that the picture shows which arm it is
        elbow = renderer.body_position(state, state.model.arm_links(robot)[3])
        moment.focus += [elbow] if elbow is not None else []
    return moment


def _framed(renderer: Any, moment: _Moment, size: Sequence[int], caption: str) -> np.ndarray:
    """Render the moment, crop around what it shows, scale to `size`, draw the tags and caption."""
    picture = renderer.render(moment.state, moment.ghosts, moment.tints, moment.markers, points=moment.focus)
    box = crop_box(picture.points, renderer.width, renderer.height)
    width, height = int(size[0]), int(size[1])
    sx, sy = width / (box[2] - box[0]), height / (box[3] - box[1])
    image = Image.fromarray(picture.rgb).crop(box).resize((width, height), Image.Resampling.LANCZOS)
    tags = [(text, ((x - box[0]) * sx, (y - box[1]) * sy), colour)
            for (text, _, colour), (x, y) in zip(moment.tags, picture.points)]
    return draw_labels(np.asarray(image), tags, caption)


def _picture(start: WorldState, group: _Group, step: int, action: str, size: Sequence[int]) -> Snapshot:
    """The snapshot of one group: its chosen failure, in the world its stage started from, with
    the arm in the configuration the failure recorded."""
    failures = list(group.failures)
    failure = _chosen(failures)
    robot = failure.robot or (action.split()[1] if len(action.split()) > 1 else None)
    state = start
    q = failure.config
    if robot and q is not None and len(q) == 6:
        state = state.with_joints(robot, q)
    renderer = renderer_for(state.model, RENDER_SIZE, shadows=True)
    targets = _targets(failures if group.kind is FailureKind.NO_IK else [failure])
    moment = _moment(state, robot, group.kind, failure, targets, renderer)
    short = _kind_text(group.kind, robot or "the arm", failure, len(targets), len(moment.ghosts))
    caption = f"step {step} {action.split()[0]}: {short}"
    rgb = _framed(renderer, moment, size, caption)
    comment = failure.comment + (f" (and {len(failures) - 1} more)" if len(failures) > 1 else "")
    return Snapshot(step, action, group.stage, group.kind, robot, len(failures), comment, caption, group.reason,
                    rgb, tuple(text for text, _, _ in moment.tags))


def write_snapshots(directory: str | Path, snapshots: Sequence[Snapshot], prefix: str = "") -> list[Path]:
    """Write each snapshot as a PNG and an index `snapshots.json` (captions, stages, files)."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written, index = [], []
    for i, snapshot in enumerate(snapshots, 1):
        path = directory / (prefix + snapshot.file_name(i))
        path.write_bytes(snapshot.png())
        written.append(path)
        index.append({"file": path.name, **snapshot.to_dict()})
    (directory / f"{prefix}snapshots.json").write_text(json.dumps(index, indent=2) + "\n", encoding="utf-8")
    return written
