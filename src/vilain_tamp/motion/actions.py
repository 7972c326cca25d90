"""Every domain action as a container of stages (paper IV-B: each symbolic action maps to a
serial container of grasp generation, IK, trajectory planning and collision checking).

Containers are named `<action>_<index>` after the plan step; the arm is the action's robot
argument. Sub-containers follow MTC's names (`grasp_<action>_<i>` is a SimpleGrasp,
`place_<action>_<i>` a SimplePlace) so the feedback tree reads like the paper's.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Callable, Iterator

import numpy as np

from vilain_tamp.motion.arguments import CheckArguments
from vilain_tamp.motion.containers import ActionContainer, Fallbacks, Serial, StepRef, Task
from vilain_tamp.motion.core import FunctionStage, InterfaceState, Outcome, Stage
from vilain_tamp.motion.grasps import is_elongated, place_positions, top_grasps
from vilain_tamp.motion.stages import (
    ComputeIK,
    ExecuteSkill,
    GeneratePoses,
    ModifyScene,
    MoveCartesian,
    SkillPoses,
    transit,
)
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model import slices_name
from vilain_tamp.world.pose import inverse, rot_z
from vilain_tamp.world.robots import FINGER_DEPTH, GRIPPER_OPEN
from vilain_tamp.world.scene import Item, Pose
from vilain_tamp.world.state import WorldState

APPROACH = 0.08  # m, pre-grasp distance along the approach axis
LIFT = 0.10  # m, straight up after a grasp
RETREAT = 0.10  # m, straight up after releasing
SLICE_CLEARANCE = 0.02  # m, blade above the food at the skill's start
TURNS = (0.0, math.pi / 6, -math.pi / 6, math.pi / 2, math.pi / 3, -math.pi / 3)  # place: yaw changes tried
ROUND_TURNS = TURNS + (2 * math.pi / 3, -2 * math.pi / 3, 5 * math.pi / 6, -5 * math.pi / 6, math.pi)


class UnknownAction(ValueError):
    """The plan names an action this motion level has no container for."""


# ------------------------------------------------------------------ scene edits
def _fingers(world: MotionWorld, robot: str) -> tuple[str, ...]:
    return world.model.gripper_links(robot)


def allow_fingers(world: MotionWorld, robot: str, obj: str) -> Callable[[WorldState], WorldState]:
    def edit(state: WorldState) -> WorldState:
        for link in _fingers(world, robot):
            state = state.with_allowed(obj, link)
        return state
    return edit


def forbid_fingers(world: MotionWorld, robot: str, obj: str) -> Callable[[WorldState], WorldState]:
    def edit(state: WorldState) -> WorldState:
        for link in _fingers(world, robot):
            state = state.without_allowed(obj, link)
        return state
    return edit


def _grip_width(world: MotionWorld, state: WorldState, obj: str, robot: str) -> float:
    """How far the fingers close on `obj` (2 mm of squeeze): its width across, or for a round item
    held off its middle the chord where the pads' inner edge meets it (the TCP's offset from the
    middle along its depth axis, less half the pads' depth; as `top_grasps` computes it)."""
    item = world.item_now(state, obj)
    across = min(item.size[0], item.size[1])
    if not is_elongated(item):
        tcp = state.tcp_pose(robot)
        offset = abs(float(np.dot(tcp[:3, 3] - np.asarray(item.pose.xyz), tcp[:3, 0])))
        inner = max(0.0, offset - FINGER_DEPTH / 2)
        across = 2 * math.sqrt(max((across / 2) ** 2 - inner ** 2, 0.0))
    return float(min(GRIPPER_OPEN, max(0.0, across - 0.002)))


def _chain(*edits: Callable[[WorldState], WorldState]) -> Callable[[WorldState], WorldState]:
    def edit(state: WorldState) -> WorldState:
        for e in edits:
            state = e(state)
        return state
    return edit


# ------------------------------------------------------------------ pose sources
def grasp_source(obj: str, offsets: tuple[float, ...] = (0.0, 0.25, -0.25), near: str | None = None,
                 chords: tuple[float, ...] = (0.0,)):
    """Grasp poses of `obj`, best first; with `near` (a robot), grasp points on that robot's side
    of the object come first (a fixture hold leaves the far side to the other arm's knife)."""
    def source(state: InterfaceState, world: MotionWorld) -> Iterator[tuple[np.ndarray, str, float]]:
        if not state.world.is_present(obj):
            return
        item = world.item_now(state.world, obj)
        surface = world.support_surface(state.world, obj)
        cands = list(top_grasps(item, np.asarray(item.pose.xyz), surface, offsets=offsets, chords=chords))
        if near is not None and not is_elongated(item):  # an elongated food is held at its ends anyway
            base = world.kinematics(near).base[:2, 3]
            cands.sort(key=lambda c: (round(float(np.linalg.norm(c.tcp[:2, 3] - base)), 2), c.cost))
        for cand in cands:
            yield cand.tcp, cand.label, cand.cost
    return source


def place_source(obj: str, location: str, exact_pose: np.ndarray | None = None):
    """Poses of the TCP that put the held object inside `location` (or at `exact_pose`)."""
    def source(state: InterfaceState, world: MotionWorld) -> Iterator[tuple[np.ndarray, str, float]]:
        ws = state.world
        attachment = ws.attachments.get(obj)
        if attachment is None:
            return
        obj_T_tcp = inverse(attachment.tcp_T_object)
        if exact_pose is not None:
            yield exact_pose @ obj_T_tcp, "back to its place", 0.0
            return
        loc = world.scene.location(location)
        T_obj = ws.object_pose(obj)
        item = world.item_now(ws, obj)
        zmin, _ = item.z_range()
        height_above = T_obj[2, 3] - zmin
        z = loc.surface_z + height_above + 0.002
        positions = [loc.centre] if loc.round else list(place_positions(loc, item))
        round_item = item.shape in ("sphere", "ellipsoid") and abs(item.size[0] - item.size[1]) < 1e-6
        # a round item may be turned freely about z, which swings a tilted grasp towards the arm
        turns = ROUND_TURNS if round_item else TURNS
        for k, (x, y) in enumerate(positions):
            for j, dyaw in enumerate(turns):
                if not loc.fits(footprint_at(item, (x, y, z), dyaw), z=outline_height(item, loc.surface_z)):
                    continue  # only poses whose footprint lies inside the usable region
                T = np.eye(4)
                T[:3, :3] = rot_z(dyaw)[:3, :3] @ T_obj[:3, :3]
                T[:3, 3] = (x, y, z)
                yield T @ obj_T_tcp, f"at ({x:+.2f}, {y:+.2f}), turned {math.degrees(dyaw):.0f} deg", k + 0.2 * j
    return source


def outline_height(item: Item, surface_z: float) -> float:
    """The height an item's outline is judged at when it stands on `surface_z`: its widest level
    for a round item (a circle outline), its bottom for the box corners of anything else."""
    zmin, zmax = item.z_range()
    round_outline = item.shape == "sphere" or (item.shape in ("cylinder", "capsule", "ellipsoid")
                                              and math.isclose(item.size[0], item.size[1]) and not item.parts)
    return surface_z + ((zmax - zmin) / 2 if round_outline else 0.0)


def footprint_at(item: Item, xyz: tuple[float, float, float], dyaw: float) -> np.ndarray:
    """Outline points (x, y rows) of the item's geometry moved to `xyz` and turned by `dyaw` about z:
    a circle for an item round about z (a sphere, an upright cylinder), else its boxes' corners."""
    sx, sy, sz = item.size
    upright = item.shape in ("cylinder", "capsule", "ellipsoid") and math.isclose(sx, sy) and not item.parts
    if (item.shape == "sphere" or upright) and not item.parts:
        angles = np.linspace(0.0, 2 * math.pi, 24, endpoint=False)
        return np.column_stack([xyz[0] + sx / 2 * np.cos(angles), xyz[1] + sx / 2 * np.sin(angles)])
    return replace(item, pose=Pose(tuple(float(v) for v in xyz), item.pose.yaw + dyaw)).corners()[:, :2]  # type: ignore[arg-type]


def fit_check(world: MotionWorld, obj: str, location: str) -> Stage:
    """`does_not_fit` when no turn of the held object puts its footprint inside the location's
    usable region (with the sizes in the failure), before any pose or IK is tried."""
    def check(stage: Stage, state: InterfaceState, ctx) -> Iterator[Outcome]:
        ws = state.world
        if ws.attachments.get(obj) is None:
            return
        loc = world.scene.location(location)
        item = world.item_now(ws, obj)
        # every turn the place poses try, and the turns that align the item with the location's axes;
        # the outline is centred on the location (an item's origin need not be its middle)
        for dyaw in ROUND_TURNS + (-item.pose.yaw, math.pi / 2 - item.pose.yaw):
            outline = footprint_at(item, (0.0, 0.0, 0.0), dyaw)
            middle = (outline.max(axis=0) + outline.min(axis=0)) / 2
            if loc.fits(outline - middle + np.asarray(loc.centre), z=outline_height(item, loc.surface_z)):
                yield Outcome(state)
                return
        corners = footprint_at(item, (0.0, 0.0, 0.0), 0.0)
        extent = (corners.max(axis=0) - corners.min(axis=0)).tolist()
        ux, uy = loc.usable_extent
        if loc.kind == "bowl":  # the slanted wall leaves less room where the object lies
            ux = uy = min(ux, 2 * loc.inner_radius_at(outline_height(item, loc.surface_z)))
        room = f"{ux:.3f} m across" if loc.round else f"{ux:.3f} x {uy:.3f} m"
        stage.fail("does_not_fit",
                   f"the {obj} ({max(extent):.3f} x {min(extent):.3f} m) does not fit in the {location} (usable {room})",
                   robot=ws.attached_to(obj), objects=(obj, location),
                   details={"object_extent": [round(v, 4) for v in sorted(extent, reverse=True)],
                            "usable_extent": [round(ux, 4), round(uy, 4)], "location": location})
    return FunctionStage("check fit", check, type_name="CheckFit")


def _cut_points(item: Item, holder_xy: list[np.ndarray]):
    """Where the blade goes down, as (point, cut axis, label), best first.

    Elongated foods (cucumber, carrot): across the long axis at 30% and 15% of the length either
    side of the middle, skipping points within 6 cm of the holding arm's TCP (it holds the other
    end). Round or short foods (apple, tomato, orange): the holding arm grasps them off the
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
            if any(np.linalg.norm(point[:2] - xy) < 0.06 for xy in holder_xy):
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


def slice_source(robot: str, tool: str, food: str):
    """Start and end TCP poses of the slicing skill: blade across the food, away from the fixture.

    Per shape (the fixture hold comes from motion/grasps.py `top_grasps`, the cut from `_cut_points`):
    - capsule, cylinder lying down, long ellipsoid or box (longer than 1.4 x its width): held
      across one end (30% or 20% of the length off the middle), cut across the other half;
    - sphere, round ellipsoid, upright cylinder or square box: held on a chord 30% or 20% of its
      width off the middle, on the holding arm's side; cut through the other half, the blade's
      plane facing the holder, so the knife's path stays clear of the fingers.
    The blade starts SLICE_CLEARANCE above the food and ends 3 mm above its support; the slices
    (discs the food's width, world/model.py) appear where the food stood.
    """
    def source(state: InterfaceState, world: MotionWorld):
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
            for j, heading in enumerate((across, across + math.pi)):
                R = rot_z(heading)[:3, :3]
                start = np.eye(4)
                start[:3, :3] = R
                start[:3, 3] = point - R @ blade_offset
                start[2, 3] = top + SLICE_CLEARANCE + blade_half - blade_offset[2]
                end = start.copy()
                end[2, 3] = surface + 0.003 + blade_half - blade_offset[2]
                yield start @ tcp_from_knife, end @ tcp_from_knife, f"{where}, heading {math.degrees(heading) % 360:.0f} deg"
    return source


# ------------------------------------------------------------------ building blocks
def _stay(name: str = "stay") -> Stage:
    return FunctionStage(name, lambda stage, state, ctx: iter([Outcome(state)]), type_name="CurrentState")


def _return_home(world: MotionWorld, robot: str) -> Stage:
    return Fallbacks("return home", [transit("move home", world, robot, "home"), _stay("stay where it is")])


def _up_from_here(world: MotionWorld, robot: str, height: float):
    def target(state: InterfaceState) -> np.ndarray:
        T = world.kinematics(robot).fk(state.world.joint_values(robot))
        T = T.copy()
        T[2, 3] += height
        return T
    return target


def _to_target(state: InterfaceState) -> np.ndarray:
    return state.prop("target_tcp")


def _grasp_phase(name: str, world: MotionWorld, robot: str, obj: str, objects: tuple[str, ...],
                 offsets=(0.0, 0.25, -0.25), near_side: bool = False) -> list[Stage]:
    """Choose a grasp, reach its pre-grasp and approach it (fingers may touch the object)."""
    touch = allow_fingers(world, robot, obj)
    # a fixture (near_side) holds a round food on a chord off its middle; a pick takes it across the middle
    source = grasp_source(obj, offsets, near=robot if near_side else None,
                          chords=tuple(abs(o) for o in offsets if o) if near_side else (0.0,))
    return [
        Serial(f"grasp_{name}", [
            GeneratePoses("generate grasp pose", world, robot, source, objects, type_name="GenerateGraspPose"),
            ComputeIK("compute ik", world, robot, objects, approach=APPROACH, edit=touch),
        ], type_name="SimpleGrasp"),
        transit("move to pre-grasp", world, robot, "pre_q"),
        MoveCartesian("approach object", world, robot, _to_target, objects, edit=touch),
    ]


def _place_phase(name: str, world: MotionWorld, robot: str, obj: str, location: str, objects: tuple[str, ...],
                 exact_pose: np.ndarray | None = None) -> list[Stage]:
    """Choose a place pose, reach the pose above it, lower, release, retreat."""
    touch_support = lambda s: s.with_allowed(obj, location)  # noqa: E731
    release = _chain(lambda s: s.detach(obj, on=location), lambda s: s.with_gripper(robot, GRIPPER_OPEN),
                     allow_fingers(world, robot, obj))
    fits: list[Stage] = [] if exact_pose is not None else [fit_check(world, obj, location)]
    return fits + [
        Serial(f"place_{name}", [
            GeneratePoses("generate place pose", world, robot, place_source(obj, location, exact_pose), objects,
                          empty_kind="no_place_pose", type_name="GeneratePlacePose"),
            ComputeIK("compute ik", world, robot, objects, approach=APPROACH, edit=touch_support, approach_world_z=True),
        ], type_name="SimplePlace"),
        transit("move to pre-place", world, robot, "pre_q"),
        MoveCartesian("lower object", world, robot, _to_target, objects, edit=touch_support),
        ModifyScene("release object", release, world, robot, kind="gripper"),
        MoveCartesian("retreat", world, robot, _up_from_here(world, robot, RETREAT), objects),
        ModifyScene("forget contact", _chain(forbid_fingers(world, robot, obj), lambda s: s.without_allowed(obj, location)), world, robot),
    ]


def _close_and_attach(world: MotionWorld, robot: str, obj: str) -> Stage:
    def edit(state: WorldState) -> WorldState:
        return forbid_fingers(world, robot, obj)(state.with_gripper(robot, _grip_width(world, state, obj, robot)).attach(obj, robot))
    return ModifyScene("close gripper and attach", edit, world, robot, kind="gripper")


def _lift(world: MotionWorld, robot: str, obj: str, support: str, objects) -> list[Stage]:
    return [
        ModifyScene("allow support contact", lambda s: s.with_allowed(obj, support), world, robot),
        MoveCartesian("lift object", world, robot, _up_from_here(world, robot, LIFT), objects),
        ModifyScene("forget support contact", lambda s: s.without_allowed(obj, support), world, robot),
    ]


# ------------------------------------------------------------------ search helpers
def state_signature(state: InterfaceState):
    """A hashable summary of the planning scene (rounded), to recognise a situation seen before."""
    ws = state.world
    parts: list = []
    for robot in sorted(ws.joints):
        parts.append(np.round(ws.joints[robot], 5).tobytes())
        parts.append(round(ws.grippers[robot], 4))
    for name in sorted(ws.poses):
        parts.append((name, np.round(ws.poses[name], 5).tobytes(), ws.supports.get(name)))
    for name in sorted(ws.attachments):
        a = ws.attachments[name]
        parts.append((name, a.robot, np.round(a.tcp_T_object, 5).tobytes()))
    parts.append(tuple(sorted(tuple(sorted(p)) for p in ws.allowed)))
    return hash(tuple(parts))


def unreachable_where_it_stood(start: WorldState, obj: str):
    """`hopeless` test: only IK-reachability failures, and the object still stands where it began.

    An empty IK answer depends on the target pose alone, and the target follows from the
    object's pose; if no earlier action moved the object, no earlier choice can change it.
    """
    def hopeless(state: InterfaceState, failures) -> bool:
        if any(f.kind != "no_ik" for f in failures):
            return False
        ws = state.world
        if not ws.is_present(obj) or ws.attached_to(obj) or not start.is_present(obj) or start.attached_to(obj):
            return False
        return bool(np.allclose(ws.object_pose(obj), start.object_pose(obj), atol=1e-6))
    return hopeless


def grasp_culprit(steps: list[StepRef], position: int):
    """`culprit` test: an IK-only failure on a held object depends only on how it was grasped.

    Returns the index of the action that grasped the object, so the search jumps straight back
    to it instead of trying every choice of the actions in between.
    """
    obj = steps[position].args[1] if len(steps[position].args) > 1 else None
    grabbers = [i for i in range(position) if steps[i].action in ("pick", "equip_tool") and steps[i].args[1:2] == (obj,)]

    def culprit(state: InterfaceState, failures) -> int | None:
        if obj is None or not grabbers or any(f.kind != "no_ik" for f in failures):
            return None
        if state.world.attached_to(obj) is None:
            return None
        target = grabbers[-1]
        return target if target < position - 1 else None  # the previous action backtracks anyway

    return culprit


# ------------------------------------------------------------------ the actions
def build_action(step: StepRef, world: MotionWorld, start: WorldState | None = None) -> ActionContainer:
    """The container realising one plan step (`start`: the plan's first state, for `hopeless`)."""
    builder = _BUILDERS.get(step.action)
    if builder is None:
        raise UnknownAction(f"no motion container for action {step.action!r}")
    action = builder(step, world)
    action.signature = state_signature
    geometric = None
    if step.action == "serve_food":
        geometric = destination_unreachable(action.name)
    elif start is not None and len(step.args) > 1:
        geometric = unreachable_where_it_stood(start, step.args[1])
    action.hopeless = unfixable_or(geometric)
    return action


def _action(step: StepRef, stages: list[Stage], type_name: str) -> ActionContainer:
    """The action's container: its arguments are checked against the world before any motion."""
    return ActionContainer(step, [CheckArguments(step)] + stages, type_name=type_name)


#: failure kinds no earlier motion choice can change: what stands where and who holds what
#: follow from the symbolic steps alone, and an object's size from the scene
UNFIXABLE_KINDS = ("state_mismatch", "does_not_fit")


def unfixable_or(other):
    """`hopeless` test: a step that contradicts the world, or an object that fits the target in
    no orientation, cannot be fixed by backtracking; otherwise ask `other`."""
    def hopeless(state: InterfaceState, failures) -> bool:
        if any(f.kind in UNFIXABLE_KINDS for f in failures):
            return True
        return bool(other is not None and other(state, failures))
    return hopeless


def destination_unreachable(name: str):
    """`hopeless` test for actions that grasp and place in one go (serve_food).

    If only the placing phase failed, and only for lack of IK, the destination is out of reach
    for every grasp this action itself chose; nothing an earlier action does changes that.
    """
    phase = f"place_{name}"

    def hopeless(state: InterfaceState, failures) -> bool:
        placing = [f for f in failures if phase in f.stage_path]
        later = [f for f in failures if len(f.stage_path) > 2 and f.stage_path[2] in _AFTER_PLACE]
        return bool(placing) and all(f.kind == "no_ik" for f in placing) and not later

    return hopeless


# the stages that follow the choice of a place pose in `_place_phase`
_AFTER_PLACE = ("move to pre-place", "lower object", "release object", "retreat", "forget contact", "return home")


def _pick(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, obj, loc = step.args
    name = f"{step.action}_{step.index}"
    objects = (obj, loc)
    stages = _grasp_phase(name, world, robot, obj, objects) + [_close_and_attach(world, robot, obj)]
    stages += _lift(world, robot, obj, loc, objects) + [_return_home(world, robot)]
    return _action(step, stages, type_name="Pick")


def _place(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, obj, loc = step.args
    name = f"{step.action}_{step.index}"
    stages = _place_phase(name, world, robot, obj, loc, (obj, loc)) + [_return_home(world, robot)]
    return _action(step, stages, type_name="Place")


def _equip_tool(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, tool, holder, _food = step.args
    name = f"{step.action}_{step.index}"
    objects = (tool, holder)
    stages = _grasp_phase(name, world, robot, tool, objects, offsets=(0.0, 0.2, -0.2))
    stages += [_close_and_attach(world, robot, tool)] + _lift(world, robot, tool, holder, objects)
    stages.append(_return_home(world, robot))
    return _action(step, stages, type_name="Pick")


def _unequip_tool(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, tool, holder = step.args
    name = f"{step.action}_{step.index}"
    slot = world.scene.item(tool).pose.matrix() if world.scene.has(tool) and world.scene.item(tool).on == holder else None
    stages = _place_phase(name, world, robot, tool, holder, (tool, holder), exact_pose=slot) + [_return_home(world, robot)]
    return _action(step, stages, type_name="Place")


def _fixture(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, food, ws = step.args
    name = f"{step.action}_{step.index}"
    objects = (food, ws)
    stages = _grasp_phase(name, world, robot, food, objects, offsets=(0.3, -0.3, 0.2, -0.2), near_side=True)
    def hold(state: WorldState) -> WorldState:
        state = allow_fingers(world, robot, food)(state.with_gripper(robot, _grip_width(world, state, food, robot)))
        return state.hold_down(food, robot)
    stages.append(ModifyScene("close gripper (hold down)", hold, world, robot, kind="gripper"))
    return _action(step, stages, type_name="Fixture")


def _slice(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, tool, food, ws = step.args
    name = f"{step.action}_{step.index}"
    objects = (food, ws)
    cutting = _chain(lambda s: s.with_allowed(tool, food), lambda s: s.with_allowed(tool, ws))

    def into_slices(state: WorldState) -> WorldState:
        pose = state.object_pose(food)
        slices = slices_name(food)
        thickness = world.model.objects[slices].size[2]
        T = np.eye(4)
        T[:3, :3] = rot_z(math.atan2(pose[1, 0], pose[0, 0]))[:3, :3]
        T[:3, 3] = (pose[0, 3], pose[1, 3], world.support_surface(state, food) + thickness / 2 + 0.001)
        support = state.support_of(food) or ws
        holder = state.fixtured_by(food)
        state = state.remove_object(food).add_object(slices, T, on=support)
        if holder is not None:  # the fixturing arm now holds the slices down until clean_up
            state = state.hold_down(slices, holder)
        state = state.with_allowed(tool, slices)
        for other in world.model.robots:
            if other != robot:
                state = allow_fingers(world, other, slices)(state)
        return state

    stages: list[Stage] = [
        SkillPoses(f"slice poses {name}", world, robot, slice_source(robot, tool, food), objects, edit=cutting),
        transit("move to skill start", world, robot, "goal_q"),
        ExecuteSkill("slice (learned skill)", world, robot, edit=cutting),
        ModifyScene("food becomes slices", into_slices, world, robot),
        MoveCartesian("retreat", world, robot, _up_from_here(world, robot, RETREAT), objects),
        ModifyScene("forget cutting contact", _chain(lambda s: s.without_allowed(tool, food), lambda s: s.without_allowed(tool, ws),
                                                      lambda s: s.without_allowed(tool, slices_name(food))), world, robot),
        _return_home(world, robot),
    ]
    return _action(step, stages, type_name="Slice")


def _clean_up(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, food = step.args
    held = slices_name(food)

    def release(state: WorldState) -> WorldState:
        return state.release_hold(held).release_hold(food).with_gripper(robot, GRIPPER_OPEN)

    stages: list[Stage] = [
        ModifyScene("open gripper", release, world, robot, kind="gripper"),
        MoveCartesian("retreat", world, robot, _up_from_here(world, robot, RETREAT), (food,)),
        ModifyScene("forget contact", lambda s: forbid_fingers(world, robot, held)(s) if s.is_present(held) else forbid_fingers(world, robot, food)(s), world, robot),
        _return_home(world, robot),
    ]
    return _action(step, stages, type_name="CleanUp")


def _serve_food(step: StepRef, world: MotionWorld) -> ActionContainer:
    robot, food, src, dst = step.args
    name = f"{step.action}_{step.index}"
    slices = slices_name(food)
    stages = _grasp_phase(name, world, robot, slices, (food, src), offsets=(0.0,))
    stages += [_close_and_attach(world, robot, slices)] + _lift(world, robot, slices, src, (food, src))
    stages += _place_phase(name, world, robot, slices, dst, (food, dst)) + [_return_home(world, robot)]
    return _action(step, stages, type_name="ServeFood")


_BUILDERS = {
    "pick": _pick,
    "place": _place,
    "equip_tool": _equip_tool,
    "unequip_tool": _unequip_tool,
    "fixture": _fixture,
    "slice": _slice,
    "clean_up": _clean_up,
    "serve_food": _serve_food,
}

ACTION_NAMES = tuple(_BUILDERS)


def build_plan(steps: list[StepRef], world: MotionWorld, start: WorldState | None = None) -> Task:
    """The whole plan as one task: each action starts where the previous ended."""
    actions = [build_action(step, world, start) for step in steps]
    for position, action in enumerate(actions):
        action.culprit = grasp_culprit(list(steps), position)
    return Task("plan", actions)
