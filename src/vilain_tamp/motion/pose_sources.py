"""Where an action may put the gripper or the held object: grasp, place and slice poses, and fit.

Pose sources are plain functions `(interface state, world) -> candidates, best first` that the
generator stages (motion/stages.py) turn into outcomes; `fit_check` is the stage that refuses a
place before any pose is tried when physics lets the object rest at none of the first spots.
"""

from __future__ import annotations

import itertools
import math
from collections import Counter
from typing import Iterator, Sequence

import numpy as np

from vilain_tamp.contract.measures import FitMeasure
from vilain_tamp.motion.core import FunctionStage, InterfaceState, Outcome, SearchContext, Stage
from vilain_tamp.motion.grasps import FINGERTIP_CLEARANCE, SCOOP_CLEARANCE, is_elongated, top_grasps
from vilain_tamp.motion.placement import judge_release
from vilain_tamp.motion.room import Spot, footprint_at, free_spots
from vilain_tamp.motion.skill_stages import SkillPoseSource
from vilain_tamp.motion.stages import PoseSource
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.pose import inverse, rot_z
from vilain_tamp.world.scene.types import Item
from vilain_tamp.world.state import WorldState

SLICE_CLEARANCE = 0.02  # m, blade above the food at the skill's start
#: m, least distance along an elongated food between the holding TCP and the cut: the 2F-85's
#: fingers are about 2.2 cm wide along the food, plus the blade and a margin (collision decides the rest)
HOLDER_CLEARANCE = 0.035
TURNS = (0.0, math.pi / 6, -math.pi / 6, math.pi / 2, math.pi / 3, -math.pi / 3)  # place: yaw changes tried
#: spots the fit check judges by physics before it gives up on a location
MAX_CHECKED = 32
ROUND_TURNS = TURNS + (2 * math.pi / 3, -2 * math.pi / 3, 5 * math.pi / 6, -5 * math.pi / 6, math.pi)


def grasp_source(obj: str, offsets: tuple[float, ...] = (0.0, 0.25, -0.25), near: str | None = None,
                 chords: tuple[float, ...] = (0.0,)) -> PoseSource:
    """Grasp poses of `obj`, best first; with `near` (a robot), grasp points on that robot's side
    of the object come first (a fixture hold leaves the far side to the other arm's knife)."""
    def source(state: InterfaceState, world: MotionWorld) -> Iterator[tuple[np.ndarray, str, float]]:
        if not state.world.is_present(obj):
            return
        item = world.item_now(state.world, obj)
        surface = world.support_surface(state.world, obj)
        clearance = SCOOP_CLEARANCE if world.model.objects[obj].kind == "slices" else FINGERTIP_CLEARANCE
        cands = list(top_grasps(item, np.asarray(item.pose.xyz), surface, offsets=offsets, chords=chords,
                                clearance=clearance))
        if near is not None and not is_elongated(item):  # an elongated food is held at its ends anyway
            base = world.kinematics(near).base[:2, 3]
            cands.sort(key=lambda c: (round(float(np.linalg.norm(c.tcp[:2, 3] - base)), 2), c.cost))
        for cand in cands:
            yield cand.tcp, cand.label, cand.cost
    return source


def place_source(obj: str, location: str, exact_pose: np.ndarray | None = None) -> PoseSource:
    """Poses of the TCP that let the held object go where physics says it comes to rest in
    `location` (motion/placement.py), in the outline rule's order (or at `exact_pose`)."""
    def source(state: InterfaceState, world: MotionWorld) -> Iterator[tuple[np.ndarray, str, float]]:
        ws = state.world
        attachment = ws.attachments.get(obj)
        if attachment is None:
            return
        obj_T_tcp = inverse(attachment.tcp_T_object)
        if exact_pose is not None:
            yield exact_pose @ obj_T_tcp, "back to its place", 0.0
            return
        for spot, T in _release_poses(world, ws, obj, location):
            if judge_release(world, ws, obj, location, T).stable:
                yield T @ obj_T_tcp, f"at ({spot.x:+.2f}, {spot.y:+.2f}), turned {math.degrees(spot.dyaw):.0f} deg", spot.rank
    return source


def _release_poses(world: MotionWorld, ws: WorldState, obj: str, location: str) -> Iterator[tuple[Spot, np.ndarray]]:
    """The outline rule's spots for the held `obj` on `location`, best first, each with the pose
    (world) the object is let go at: 2 mm above where it would stand."""
    loc = world.scene.location(location)
    T_obj = ws.object_pose(obj)
    item = world.item_now(ws, obj)
    zmin, _ = item.z_range()
    z = loc.surface_z + (T_obj[2, 3] - zmin) + 0.002
    others = _others_on(world, ws, location, obj)
    serving = world.model.objects[obj].kind == "slices"
    for spot in free_spots(loc, item, z, _turns(item, others), others, serving=serving):
        T = np.eye(4)
        T[:3, :3] = rot_z(spot.dyaw)[:3, :3] @ T_obj[:3, :3]
        T[:3, 3] = (spot.x, spot.y, z + spot.lift)
        yield spot, T


def _turns(item: Item, others: Sequence[Item] = ()) -> tuple[float, ...]:
    """Yaw changes a place tries: a round item may be turned freely about z (which swings a tilted
    grasp towards the arm), anything else by a few turns; beside objects already there, also the
    turns that lie it parallel to each of them (servings side by side)."""
    round_item = item.shape in ("sphere", "ellipsoid") and abs(item.size[0] - item.size[1]) < 1e-6
    turns = ROUND_TURNS if round_item else TURNS
    beside: list[float] = []
    for other in others:
        parallel = math.remainder(other.pose.yaw - item.pose.yaw, math.pi)
        beside += [t for t in (parallel, parallel + math.pi) if all(abs(math.remainder(t - u, 2 * math.pi)) > 1e-3 for u in turns + tuple(beside))]
    return turns + tuple(beside)


def _others_on(world: MotionWorld, ws: WorldState, location: str, obj: str) -> list[Item]:
    """The objects standing on `location` now, other than `obj`."""
    return [world.item_now(ws, name) for name in ws.objects_on(location) if name != obj]


def fit_check(world: MotionWorld, obj: str, location: str) -> Stage:
    """Before any pose or IK is tried: does the held object come to rest in `location` at one of
    the first MAX_CHECKED spots the outline rule proposes (judged by physics)? If not, the failure
    is the physical cause most of them show (slides off, rests on the rim, falls out, no room)."""
    def check(stage: Stage, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        ws = state.world
        if ws.attachments.get(obj) is None:
            return
        verdicts = []
        for _, T in itertools.islice(_release_poses(world, ws, obj, location), MAX_CHECKED):
            verdict = judge_release(world, ws, obj, location, T)
            if verdict.stable:
                yield Outcome(state)
                return
            verdicts.append(verdict)
        if not verdicts:  # no spot at all: nothing to let go at (cannot happen for a real location)
            yield Outcome(state)
            return
        causes = Counter(v.cause for v in verdicts)
        top = max(causes, key=lambda cause: (causes[cause], -[v.cause for v in verdicts].index(cause)))
        first = next(v for v in verdicts if v.cause == top)
        item = world.item_now(ws, obj)
        corners = footprint_at(item, (0.0, 0.0, 0.0), 0.0)
        extent = sorted((corners.max(axis=0) - corners.min(axis=0)).tolist(), reverse=True)
        occupants = sorted(world.model.item_of(n) for n in ws.objects_on(location) if n != obj)
        stage.fail(str(top), first.comment, robot=ws.attached_to(obj), objects=(world.model.item_of(obj), location),
                   location=location,
                   fit=FitMeasure(location, tuple(round(v, 4) for v in extent), occupied_by=tuple(occupants)),
                   details={"checked": len(verdicts), "causes": {str(cause): n for cause, n in sorted(causes.items())}})
    return FunctionStage("check fit", check, type_name="CheckFit")


def _cut_points(item: Item, holder_xy: list[np.ndarray]) -> Iterator[tuple[np.ndarray, np.ndarray, str]]:
    """Where the blade goes down, as (point, cut axis, label), best first.

    Elongated foods (cucumber, carrot): across the long axis at 30% and 15% of the length either
    side of the middle, skipping points within HOLDER_CLEARANCE of the holding arm's TCP (it
    holds the other end; a lemon, 8 cm long, keeps only the cuts on its far half). Round or short foods (apple, tomato, orange): the holding arm grasps them off the
    middle (motion/grasps.py), so the cut goes through the other half, mirrored about the middle,
    with the blade's plane facing the holder; a food held at the middle has no such cut.
    """
    centre = np.asarray(item.pose.xyz, dtype=float)
    c, s = math.cos(item.pose.yaw), math.sin(item.pose.yaw)
    sx, sy = item.size[0], item.size[1]
    width = min(sx, sy)
    if is_elongated(item):
        length = max(sx, sy)
        axis = np.array([c, s, 0.0]) if sx >= sy else np.array([-s, c, 0.0])
        for frac in (0.3, -0.3, 0.15, -0.15):
            point = centre + axis * (frac * length)
            if any(np.linalg.norm(point[:2] - xy) < HOLDER_CLEARANCE for xy in holder_xy):
                continue
            yield point, axis, f"cut at {frac:+.2f} length"
        return
    for xy in holder_xy:
        away = centre[:2] - xy
        distance = float(np.linalg.norm(away))
        if distance < 0.1 * width or distance > width:  # held at the middle, or not this food's holder
            continue
        axis = np.array([away[0] / distance, away[1] / distance, 0.0])
        for frac in (1.0, 0.6):
            offset = min(frac * distance, 0.35 * width)
            yield centre + axis * offset, axis, f"cut {100 * offset:.1f} cm off the middle, away from the holder"


def slice_source(robot: str, tool: str, food: str) -> SkillPoseSource:
    """Start and end TCP poses of the slicing skill: blade across the food, away from the fixture.

    Per shape (the fixture hold comes from motion/grasps.py `top_grasps`, the cut from `_cut_points`):
    - capsule, cylinder lying down, long ellipsoid or box (longer than 1.4 x its width): held
      across one end (30% or 20% of the length off the middle), cut across the other half;
    - sphere, round ellipsoid, upright cylinder or square box: held on a chord 30% or 20% of its
      width off the middle, on the holding arm's side; cut through the other half, the blade's
      plane facing the holder, so the knife's path stays clear of the fingers.
    The blade starts SLICE_CLEARANCE above the food and ends 3 mm above its support; the slices
    (discs the food's width, world/model/__init__.py) appear where the food stood.
    """
    def source(state: InterfaceState, world: MotionWorld) -> Iterator[tuple[np.ndarray, np.ndarray, str]]:
        ws = state.world
        attachment = ws.attachments.get(tool)
        if attachment is None or not ws.is_present(food):
            return
        knife = world.scene.item(tool)
        blade = knife.parts[0] if knife.parts else None
        blade_offset = np.asarray(blade.offset if blade else (0.0, 0.0, 0.0))
        blade_half = (blade.size[2] if blade else knife.size[2]) / 2.0
        item = world.item_now(ws, food)
        _, top = item.z_range()
        surface = world.support_surface(ws, food)
        holders = [r for r in world.model.robots if r != robot]
        holder_xy = [ws.tcp_pose(r)[:2, 3] for r in holders]
        tcp_from_knife = inverse(attachment.tcp_T_object)
        for point, axis, where in _cut_points(item, holder_xy):
            across = math.atan2(axis[1], axis[0]) + math.pi / 2
            for heading in (across, across + math.pi):
                R = rot_z(heading)[:3, :3]
                start = np.eye(4)
                start[:3, :3] = R
                start[:3, 3] = point - R @ blade_offset
                start[2, 3] = top + SLICE_CLEARANCE + blade_half - blade_offset[2]
                end = start.copy()
                end[2, 3] = surface + 0.003 + blade_half - blade_offset[2]
                yield start @ tcp_from_knife, end @ tcp_from_knife, f"{where}, heading {math.degrees(heading) % 360:.0f} deg"
    return source
