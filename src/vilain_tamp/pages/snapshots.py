"""Failure snapshots: a picture of the moment each geometric failure happened.

For a motion failure the plan is planned again up to the failed step (pages/moment.py), and
each failed stage's failures, grouped by kind, become one picture of the world that stage
started from: the arm in the colliding or last reached configuration with the colliding pair
tinted and dots where it touches, or see-through ghosts of the gripper (and what it holds) at
the target poses that have no IK; the arm, the objects and the pair are labelled, and the
frame is cropped around them. The feedback's reason comes first, then the other stages the
summary shows, then stages that failed on some tries only. Nothing renders unless asked.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from PIL import Image

from vilain_tamp.contract.budgets import WALL_CLOCK_LIMIT_S
from vilain_tamp.contract.failures import Failure
from vilain_tamp.contract.feedback import Feedback, FeedbackSource
from vilain_tamp.motion.core import Stage
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.pages.html import image_bytes
from vilain_tamp.pages.moment import Replanned, decisive_stages, replan_to_failure, stage_input
from vilain_tamp.pages.render import GHOST_RGBA, HIT_RGBA, OTHER_HIT_RGBA, Ghost, crop_box, draw_labels, renderer_for
from vilain_tamp.symbolic.plans import PlanStep, parse_plan_text
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import inverse
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState

__all__ = ["GEOMETRIC_KINDS", "Snapshot", "Snapshots", "failure_snapshots", "write_snapshots"]

#: failure kinds with a geometric cause a picture can show
GEOMETRIC_KINDS = ("no_ik", "collision", "cartesian_incomplete", "no_path", "skill_pose_infeasible",
                   "state_mismatch", "does_not_fit", "no_place_pose", "no_grasp")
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
    kind: str
    robot: str | None
    count: int
    comment: str
    caption: str
    decisive: bool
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
        return {"step": self.step, "action": self.action, "stage": self.stage, "kind": self.kind, "robot": self.robot,
                "count": self.count, "comment": self.comment, "caption": self.caption, "decisive": self.decisive,
                "reason": self.reason, "labels": list(self.labels)}


@dataclass
class Snapshots:
    """The snapshots of one feedback, and a note when the moment could not be (fully) recovered."""

    items: list[Snapshot]
    note: str = ""


def _steps(plan: Sequence[PlanStep | str]) -> list[PlanStep]:
    if all(isinstance(s, PlanStep) for s in plan):
        return list(plan)  # type: ignore[arg-type]
    return parse_plan_text("\n".join(str(s) for s in plan)).steps


def failure_snapshots(scene: Scene, plan: Sequence[PlanStep | str], feedback: Feedback | None, seed: int, *,
                      size: Sequence[int] = (640, 360), limit: int = 6, motion_time_s: float = WALL_CLOCK_LIMIT_S,
                      world: MotionWorld | None = None) -> Snapshots:
    """Pictures of the geometric failures behind a motion feedback (empty for any other feedback).

    `world` (a MotionWorld of `scene`) may be shared by the calls of one page."""
    if feedback is None or feedback.source is not FeedbackSource.MOTION or feedback.failed_step is None or not feedback.failures:
        return Snapshots([])
    if not any(f.kind.value in GEOMETRIC_KINDS for f in feedback.failures):
        return Snapshots([])
    steps = _steps(plan)
    if not 1 <= feedback.failed_step <= len(steps):
        return Snapshots([], f"the failed step {feedback.failed_step} is not in the plan")
    again = replan_to_failure(scene, steps, feedback.failed_step, seed, motion_time_s, world)
    if again.action is None:
        return Snapshots([], again.note)
    groups = _groups(again, feedback.reason)
    text = " ".join((steps[feedback.failed_step - 1].action,) + tuple(steps[feedback.failed_step - 1].args)).lower()
    items = [_picture(again, stage, kind, failures, decisive, reason, feedback.failed_step, text, size)
             for stage, kind, failures, decisive, reason in groups[:limit]]
    return Snapshots(items, _difference(again, feedback))


def _groups(again: Replanned, reason: Any) -> list[tuple[Stage, str, list[Failure], bool, bool]]:
    """(stage, kind, failures, decisive, is the reason) per failed stage and kind, in showing order."""
    assert again.action is not None
    decisive = decisive_stages(again.action)
    others = [s for s in again.action.walk() if s.failures and s not in decisive]
    reason_kind = getattr(reason, "value", reason)
    groups = []
    for stage in decisive + others:
        kinds: dict[str, list[Failure]] = {}
        for failure in stage.failures:
            if failure.kind.value in GEOMETRIC_KINDS:
                kinds.setdefault(failure.kind.value, []).append(failure)
        for kind, failures in kinds.items():
            groups.append((stage, kind, failures, stage in decisive, stage in decisive and kind == reason_kind))
    first = next((g for g in groups if g[4]), None)
    if first is not None:  # only the first group of the reason's kind is "the reason"
        groups = [first] + [(s, k, f, d, False) for s, k, f, d, _ in groups if (s, k) != (first[0], first[1])]
    return groups


def _difference(again: Replanned, feedback: Feedback) -> str:
    """A note when planning again met other failures at the failed step than the record holds."""
    assert again.action is not None
    stored = Counter(("/".join(f.stage_path), f.kind.value) for f in feedback.failures)
    found = Counter(("/".join(f.stage_path), f.kind.value) for s in again.action.walk() for f in s.failures)
    if stored == found:
        return ""
    return (f"planned again with the same seed, step {feedback.failed_step} met {sum(found.values())} failures where "
            f"the record has {sum(stored.values())}: the pictures show the failures met again")


def _chosen(failures: list[Failure]) -> Failure:
    """The failure a group's picture shows: of collisions, one with the most frequent first pair."""
    hits = [f for f in failures if f.collisions]
    if not hits:
        return failures[0]
    top = Counter(f.collisions[0] for f in hits).most_common(1)[0][0]
    return next(f for f in hits if f.collisions[0] == top)


def _kind_text(kind: str, robot: str, failure: Failure, poses: int, ghosts: int) -> str:
    if kind == "no_ik":
        shown = f", {ghosts} shown" if ghosts < poses else ""
        return f"{robot} has no IK at {poses} target pose{'s' if poses != 1 else ''} (blue ghosts{shown})"
    if failure.collisions:
        a, b = failure.collisions[0]
        more = f" (+{len(failure.collisions) - 1} pairs)" if len(failure.collisions) > 1 else ""
        what = "straight move blocked" if kind == "cartesian_incomplete" else kind.replace("_", " ")
        return f"{robot}: {what}: {a} hits {b}{more}"
    if kind == "cartesian_incomplete":
        return f"{robot}: straight move stopped part-way (ghost: its goal)"
    if kind == "no_path":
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
        T = failure.details.get("target_tcp")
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


def _moment(state: WorldState, robot: str | None, kind: str, failure: Failure, targets: list[np.ndarray],
            renderer: Any) -> _Moment:
    """Compose the picture of one failure in the world its stage started from."""
    moment = _Moment(state)
    if robot and kind in ("no_ik", "cartesian_incomplete"):
        moment.ghosts += [g for g in (_ghost(state, robot, T) for T in targets[:MAX_GHOSTS]) if g is not None]
    goal_q = failure.details.get("goal_q")
    if robot and kind == "no_path" and goal_q is not None:
        ghost = _ghost(state, robot, state.model.kinematics(robot).fk(np.asarray(goal_q, float)))
        moment.ghosts += [ghost] if ghost is not None else []
    for pair in failure.collisions:
        for body in pair:
            owned = robot is not None and state.model.owner(body) == robot
            moment.tints.setdefault(body, HIT_RGBA if owned else OTHER_HIT_RGBA)
    if failure.collisions:
        moment.markers = [(p, HIT_RGBA) for p in renderer.contacts(state, failure.collisions)[:40]]
    if robot:
        moment.tags.append((robot, tuple(float(v) for v in state.tcp_pose(robot)[:3, 3]), WHITE))
    named = list(failure.objects) + [str(v) for k, v in failure.details.items() if k in ("object", "location")]
    for name in dict.fromkeys(named):
        shown = _present_name(state, name)
        position = renderer.body_position(state, shown) if shown else None
        if shown and position is not None:
            moment.tags.append((shown if shown == name else f"{name} ({shown})", position, YELLOW))
            if kind in ("state_mismatch", "does_not_fit", "no_place_pose", "no_grasp"):
                moment.tints.setdefault(shown, FOCUS_RGBA)
    for body in dict.fromkeys(b for pair in failure.collisions[:3] for b in pair):
        position = renderer.body_position(state, body)
        if position is not None and not any(text == body for text, _, _ in moment.tags):
            moment.tags.append((body, position, RED))
    tips = [tuple(float(v) for v in (g.delta @ state.tcp_pose(robot))[:3, 3]) for g in moment.ghosts] if robot else []
    if tips:
        moment.tags.append(("target, no IK" if kind == "no_ik" else "goal", tips[0], CYAN))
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
    image = Image.fromarray(picture.rgb).crop(box).resize((width, height), Image.LANCZOS)
    tags = [(text, ((x - box[0]) * sx, (y - box[1]) * sy), colour)
            for (text, _, colour), (x, y) in zip(moment.tags, picture.points)]
    return draw_labels(np.asarray(image), tags, caption)


def _picture(again: Replanned, stage: Stage, kind: str, failures: list[Failure], decisive: bool, reason: bool,
             step: int, action: str, size: Sequence[int]) -> Snapshot:
    """The snapshot of one group: its chosen failure, in the arm configuration it recorded."""
    failure = _chosen(failures)
    robot = failure.robot or (action.split()[1] if len(action.split()) > 1 else None)
    state = stage_input(stage, again.start)
    q = failure.config
    if robot and q is not None and len(q) == 6:
        state = state.with_joints(robot, q)
    renderer = renderer_for(state.model, RENDER_SIZE, shadows=True)
    targets = _targets(failures if kind == "no_ik" else [failure])
    moment = _moment(state, robot, kind, failure, targets, renderer)
    short = _kind_text(kind, robot or "the arm", failure, len(targets), len(moment.ghosts))
    caption = f"step {step} {action.split()[0]}: {short}"
    rgb = _framed(renderer, moment, size, caption)
    comment = failure.comment + (f" (and {len(failures) - 1} more)" if len(failures) > 1 else "")
    return Snapshot(step, action, "/".join(stage.path), kind, robot, len(failures), comment, caption, decisive, reason,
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
