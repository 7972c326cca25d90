"""The standard stages: grasp and place generation, IK, straight-line moves, transit,
scene changes and learned-skill placeholders.

Properties passed between stages (on the interface state):
  target_tcp  world pose the TCP should reach (from a generator)
  goal_q      arm configuration at target_tcp (from ComputeIK)
  pre_q       arm configuration at the approach pose before it (from ComputeIK)
  label       what the generator chose, for feedback
"""

from __future__ import annotations

from typing import Callable, Iterable, Iterator

import numpy as np

from vilain_tamp.contract.budgets import COLLISION_QUERIES, RRT_MAX_CHECKS
from vilain_tamp.contract.failures import collision_comment
from vilain_tamp.contract.measures import Pose
from vilain_tamp.motion.containers import Fallbacks, Limit
from vilain_tamp.motion.core import (
    BudgetExceeded,
    Connect,
    InterfaceState,
    Outcome,
    PendingConnect,
    SearchContext,
    Segment,
    Stage,
)
from vilain_tamp.motion.grasps import approach_offset
from vilain_tamp.motion.planners import plan_rrt_connect
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.events import SceneEvent, diff_states
from vilain_tamp.world.kinematics import UR5eKinematics
from vilain_tamp.world.state import WorldState

#: Largest joint jump (rad) allowed between two IK steps of a straight-line move.
MAX_CARTESIAN_JUMP = 0.35
#: Step length (m) of straight-line moves.
CARTESIAN_STEP = 0.01

SceneEdit = Callable[[WorldState], WorldState]
PoseSource = Callable[[InterfaceState, MotionWorld], Iterable[tuple[np.ndarray, str, float]]]


def _rounded(q: np.ndarray) -> tuple[float, ...]:
    """A failure's joint configuration as it is recorded (4 decimals, radians)."""
    return tuple(float(v) for v in np.round(q, 4))


def _rounded_pose(T: np.ndarray) -> Pose:
    """A failure's target pose as it is recorded (4 x 4, row by row, 4 decimals)."""
    return tuple((float(r[0]), float(r[1]), float(r[2]), float(r[3])) for r in np.round(T, 4))


def _cost(q0: np.ndarray, q1: np.ndarray) -> float:
    return float(np.sum(np.abs(np.asarray(q1) - np.asarray(q0))))


def allowed_pairs(world: WorldState) -> tuple[tuple[str, str], ...]:
    """The extra contacts allowed in a planning scene, sorted (what a segment records)."""
    return tuple(sorted(_as_pair(pair) for pair in world.allowed))


def _as_pair(pair: frozenset[str]) -> tuple[str, str]:
    """An allowed contact as a sorted pair (a body allowed to touch itself: the body twice)."""
    if len(pair) == 2:
        first, second = sorted(pair)
        return first, second
    body = next(iter(pair))
    return body, body


def segment(stage_path: tuple[str, ...], kind: str, robot: str | None, path: Iterable[np.ndarray], world: WorldState,
            comment: str = "", events: tuple[SceneEvent, ...] = ()) -> Segment:
    """A trajectory piece with the contacts it was checked with (and the scene events it causes)."""
    return Segment(stage_path, kind, robot, tuple(np.array(q) for q in path), comment, context=world,
                   allowed=allowed_pairs(world), events=events)


class GeneratePoses(Stage):
    """Generator: one outcome per candidate TCP pose (grasp, place or skill start), best first."""

    type_name = "GeneratePose"

    def __init__(self, name: str, world: MotionWorld, robot: str, source: PoseSource, objects: tuple[str, ...],
                 empty_kind: str = "no_grasp", type_name: str | None = None) -> None:
        super().__init__(name)
        self.world, self.robot, self.source, self.objects, self.empty_kind = world, robot, source, objects, empty_kind
        if type_name:
            self.type_name = type_name

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        produced = False
        for tcp, label, cost in self.source(state, self.world):
            produced = True
            yield Outcome(state.with_properties(target_tcp=tcp, label=label), cost=0.01 * cost)
        if not produced:
            self.fail(self.empty_kind, f"no candidate pose for {' '.join(self.objects)}", robot=self.robot,
                      objects=self.objects)


class ComputeIK(Stage):
    """IK over every analytic branch of target_tcp, keeping collision-free ones (and their approach).

    `edit` adjusts the planning scene at the goal (e.g. fingers may touch the grasped food);
    `approach` is the distance back along the TCP's z axis whose configuration must also be free.
    """

    type_name = "ComputeIK"

    def __init__(self, name: str, world: MotionWorld, robot: str, objects: tuple[str, ...], *,
                 approach: float = 0.08, edit: SceneEdit | None = None, max_solutions: int = 3,
                 approach_world_z: bool = False) -> None:
        super().__init__(name)
        self.world, self.robot, self.objects = world, robot, objects
        self.approach, self.edit, self.max_solutions = approach, edit, max_solutions
        self.approach_world_z = approach_world_z

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        kin = self.world.kinematics(self.robot)
        target = state.prop("target_tcp")
        world = state.world
        q_now = world.joint_values(self.robot)
        solutions = kin.ik(target, q_ref=q_now)
        label = state.properties.get("label", "")
        if not solutions:
            self.fail("no_ik", f"no IK solution for {self.robot} at the pose for {' '.join(self.objects)} ({label})",
                      robot=self.robot, objects=self.objects, target_tcp=_rounded_pose(target))
            return
        goal_world = self.edit(world) if self.edit else world
        pre_target = _back_off(target, self.approach, self.approach_world_z)
        found = 0
        for q in solutions:
            pairs = self.world.colliding_pairs(goal_world.with_joints(self.robot, q))
            if pairs:
                self.fail("collision", collision_comment(pairs), robot=self.robot, objects=self.objects, collisions=pairs,
                          config=_rounded(q))
                continue
            pre = _nearest_ik(kin, pre_target, q)
            if pre is None:
                self.fail("no_ik", f"no IK solution for the approach pose of {self.robot} ({label})",
                          robot=self.robot, objects=self.objects,
                          target_tcp=_rounded_pose(pre_target), config=_rounded(q))
                continue
            pre_pairs = self.world.colliding_pairs(world.with_joints(self.robot, pre))
            if pre_pairs:
                self.fail("collision", collision_comment(pre_pairs) + " (at the approach pose)", robot=self.robot,
                          objects=self.objects, collisions=pre_pairs, config=_rounded(pre))
                continue
            found += 1
            yield Outcome(state.with_properties(goal_q=np.array(q), pre_q=np.array(pre)), cost=0.01 * _cost(q_now, pre))
            if found >= self.max_solutions:
                return


def _back_off(tcp: np.ndarray, distance: float, world_z: bool) -> np.ndarray:
    """The approach pose: straight up in the world (placing), or back along the TCP's z (grasping)."""
    if not world_z:
        return approach_offset(tcp, distance)
    out = tcp.copy()
    out[2, 3] += distance
    return out


def _nearest_ik(kin: UR5eKinematics, T: np.ndarray, q_ref: np.ndarray, max_jump: float | None = None) -> np.ndarray | None:
    solutions = kin.ik(T, q_ref=q_ref)
    if not solutions:
        return None
    best = solutions[0]
    if max_jump is not None and np.max(np.abs(best - q_ref)) > max_jump:
        return None
    return best


class JointInterpolation(Stage):
    """Connect: the straight joint-space line from the current configuration to a goal property."""

    type_name = "JointInterpolation"

    def __init__(self, name: str, world: MotionWorld, robot: str, goal: str) -> None:
        super().__init__(name)
        self.world, self.robot, self.goal = world, robot, goal

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        q0 = state.world.joint_values(self.robot)
        q1 = _goal_config(state, self.goal, self.world, self.robot)
        path = [np.array(q0), np.array(q1)]
        hit = self.world.first_collision(state.world, self.robot, path)
        if hit is not None:
            self.fail("collision", collision_comment(hit[1]) + " (on the straight joint path)", robot=self.robot,
                      collisions=hit[1], config=_rounded(hit[0]))
            return
        yield _moved(state, self.robot, path, self.path, "transit")


class ViaHome(Stage):
    """Connect: two straight joint-space lines through the arm's home configuration.

    Cheap and deterministic; clears most obstacles on the table because home is high above it.
    """

    type_name = "ViaHome"

    def __init__(self, name: str, world: MotionWorld, robot: str, goal: str) -> None:
        super().__init__(name)
        self.world, self.robot, self.goal = world, robot, goal

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        q0 = state.world.joint_values(self.robot)
        q1 = _goal_config(state, self.goal, self.world, self.robot)
        home = np.array(self.world.home(self.robot))
        path = [np.array(q0), home, np.array(q1)]
        hit = self.world.first_collision(state.world, self.robot, path)
        if hit is not None:
            self.fail("collision", collision_comment(hit[1]) + " (on the path through home)", robot=self.robot,
                      collisions=hit[1], config=_rounded(hit[0]))
            return
        yield _moved(state, self.robot, path, self.path, "transit")


class RRTConnect(Stage):
    """Connect: OMPL RRT-Connect plus shortcutting when the straight line is blocked.

    Each search may make `max_checks` validity checks, fewer when the whole search's collision
    query budget has less left; when that budget cuts it short, or the wall-clock safety limit
    passes during it, the search stops there (BudgetExceeded) rather than report a failure the
    budget made."""

    type_name = "RRTConnect"

    def __init__(self, name: str, world: MotionWorld, robot: str, goal: str, max_checks: int = RRT_MAX_CHECKS) -> None:
        super().__init__(name)
        self.world, self.robot, self.goal, self.max_checks = world, robot, goal, max_checks

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        q0 = state.world.joint_values(self.robot)
        q1 = _goal_config(state, self.goal, self.world, self.robot)
        is_valid = self.world.validity(state.world, self.robot)
        for where, q in (("start", q0), ("goal", q1)):  # a search from or to a collision cannot succeed
            if not is_valid(q):
                pairs = self.world.colliding_pairs(state.world.with_joints(self.robot, q))
                self.fail("collision", collision_comment(pairs) + f" (at the {where} of the transit)", robot=self.robot,
                          collisions=pairs, config=_rounded(q))
                return
        limits = self.world.kinematics(self.robot).limits
        lower = np.maximum(limits[:, 0], np.minimum(q0, q1) - np.pi)
        upper = np.minimum(limits[:, 1], np.maximum(q0, q1) + np.pi)
        left = ctx.queries_left()
        budget = self.max_checks if left is None else min(self.max_checks, left)
        path = plan_rrt_connect(q0, q1, is_valid, lower, upper, budget, ctx.rng,
                                resolution=self.world.resolution(state.world, self.robot),
                                clearance=self.world.clearance(state.world, self.robot),
                                travel=self.world.travel(state.world, self.robot), stop=ctx.past_deadline)
        if path is None:
            ctx.check_clock()
            if ctx.queries_left() == 0:  # the whole search's budget ran out: not this transit's failure
                raise BudgetExceeded(f"collision query limit of {ctx.max_queries} queries reached "
                                     "(during an RRT-Connect search)", COLLISION_QUERIES)
            self.fail("no_path", f"RRT-Connect found no collision-free path for {self.robot} within {budget} "
                      f"validity check{'s' if budget != 1 else ''}", robot=self.robot,
                      goal_q=_rounded(q1), config=_rounded(q0))
            return
        yield _moved(state, self.robot, path, self.path, "transit")


def _goal_config(state: InterfaceState, goal: str, world: MotionWorld, robot: str) -> np.ndarray:
    if goal == "home":
        return np.array(world.home(robot))
    return np.asarray(state.prop(goal))


def _moved(state: InterfaceState, robot: str, path: list[np.ndarray], stage_path: tuple[str, ...], kind: str,
           comment: str = "") -> Outcome:
    seg = segment(stage_path, kind, robot, path, state.world, comment)
    end = state.with_world(state.world.with_joints(robot, path[-1]))
    cost = sum(_cost(a, b) for a, b in zip(path, path[1:]))
    return Outcome(end, (seg,), cost)


class Transit(Limit):
    """Connect: move to a goal configuration with the first planner that finds a path
    (interpolation, through home, RRT-Connect), one answer.

    Inside a plan's task (`ctx.defer_connects`) it plans nothing when expanded: its outcome has
    the arm at the goal and carries a pending connect (core.PendingConnect) that the task plans
    once every end of the plan is known (containers.Task). Both ends are checked at once (one
    validity query each): a transit from or to a collision cannot succeed, so then the planners
    run at once and record why, and no search is built on a failing end.
    """

    def __init__(self, name: str, world: MotionWorld, robot: str, goal: str, rrt_checks: int = RRT_MAX_CHECKS) -> None:
        super().__init__(name, Fallbacks(f"{name} planners", [
            JointInterpolation("interpolate", world, robot, goal),
            ViaHome("via home", world, robot, goal),
            RRTConnect("rrt connect", world, robot, goal, rrt_checks),
        ]), 1)
        self.world, self.robot, self.goal = world, robot, goal

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        if not ctx.defer_connects:
            yield from self.plan_now(state, ctx)
            return
        q0 = state.world.joint_values(self.robot)
        q1 = _goal_config(state, self.goal, self.world, self.robot)
        is_valid = self.world.validity(state.world, self.robot)
        if not (is_valid(q0) and is_valid(q1)):
            yield from self.plan_now(state, ctx)
            return
        end = state.with_world(state.world.with_joints(self.robot, q1))
        yield Outcome(end, pending=(PendingConnect(Connect(self, state)),))

    def plan_now(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        """The planners' first answer, planned now."""
        yield from super()._expand(state, ctx)

    def connect(self, start: InterfaceState, ctx: SearchContext) -> Outcome | None:
        """The deferred transit from `start`, planned as `plan_now` plans it (None: no path)."""
        return next(iter(self.plan_now(start, ctx)), None)


def transit(name: str, world: MotionWorld, robot: str, goal: str, rrt_checks: int = RRT_MAX_CHECKS) -> Stage:
    """Move to a goal configuration: interpolation first, RRT-Connect as the fallback, one answer
    (planned once both ends of the plan are known, inside a task: `Transit`)."""
    return Transit(name, world, robot, goal, rrt_checks)


class MoveCartesian(Stage):
    """Move the TCP along a straight line to a target pose (absolute or relative to now).

    `target(state) -> pose`; fails with how far it got. `edit` sets the scene used for the
    check (e.g. the fingers may touch the food they approach).
    """

    type_name = "MoveRelative"

    def __init__(self, name: str, world: MotionWorld, robot: str, target: Callable[[InterfaceState], np.ndarray],
                 objects: tuple[str, ...] = (), edit: SceneEdit | None = None, kind: str = "cartesian",
                 type_name: str | None = None) -> None:
        super().__init__(name)
        self.world, self.robot, self.target, self.objects, self.edit, self.kind = world, robot, target, objects, edit, kind
        if type_name:
            self.type_name = type_name

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        kin = self.world.kinematics(self.robot)
        world = self.edit(state.world) if self.edit else state.world
        q = np.array(world.joint_values(self.robot))
        start = kin.fk(q)
        goal = self.target(state)
        distance = float(np.linalg.norm(goal[:3, 3] - start[:3, 3]))
        steps = max(1, int(np.ceil(distance / CARTESIAN_STEP)))
        # the IK chain first, then one collision walk over all of it: the first failing step is
        # the one checking step by step met (a collision before the IK gap comes first either
        # way), except that a start already in collision is reported as such even when the
        # first step has no IK (step by step, the start was only checked with a first step)
        path = [q]
        for i in range(1, steps + 1):
            nxt = _nearest_ik(kin, _interpolate_pose(start, goal, i / steps), path[-1], MAX_CARTESIAN_JUMP)
            if nxt is None:
                break
            path.append(nxt)
        hit = self.world.first_collision(world, self.robot, path)
        if hit is not None or len(path) <= steps:
            if hit is not None:
                i, pairs, reason = max(1, hit.step), hit.pairs, collision_comment(hit.pairs)
            else:
                i, pairs, reason = len(path), (), "no IK solution close to the previous configuration"
            done = distance * (i - 1) / steps
            self.fail("cartesian_incomplete",
                      f"straight-line motion stopped at {100 * (i - 1) / steps:.0f}% ({100 * done:.1f} of {100 * distance:.1f} cm): {reason}",
                      robot=self.robot, objects=self.objects, collisions=pairs,
                      details={"fraction": (i - 1) / steps}, target_tcp=_rounded_pose(goal),
                      config=_rounded(path[i - 1]))
            return
        seg = segment(self.path, self.kind, self.robot, path, world)
        yield Outcome(state.with_world(world.with_joints(self.robot, path[-1])), (seg,),
                      sum(_cost(a, b) for a, b in zip(path, path[1:])))


def _interpolate_pose(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    """Linear in position, spherical-linear in rotation."""
    out = np.eye(4)
    out[:3, 3] = (1 - t) * a[:3, 3] + t * b[:3, 3]
    R = a[:3, :3].T @ b[:3, :3]
    angle = float(np.arccos(np.clip((np.trace(R) - 1) / 2, -1.0, 1.0)))
    if angle < 1e-9:
        out[:3, :3] = a[:3, :3]
        return out
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (2 * np.sin(angle))
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    step = np.eye(3) + np.sin(t * angle) * K + (1 - np.cos(t * angle)) * (K @ K)
    out[:3, :3] = a[:3, :3] @ step
    return out


class ModifyScene(Stage):
    """A scene change: attach, detach, open or close a gripper, hold down, slice a food.

    The resulting scene is checked like any configuration: a collision the change causes (a
    closing finger meeting a wall, slices appearing inside the other gripper) is reported here,
    with its pair, not at the next motion. The physical changes are recorded as events.
    """

    type_name = "ModifyPlanningScene"

    def __init__(self, name: str, edit: SceneEdit, world: MotionWorld, robot: str | None = None,
                 kind: str = "scene") -> None:
        super().__init__(name)
        self.edit, self.world, self.robot, self.kind = edit, world, robot, kind

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        try:
            world = self.edit(state.world)
        except (KeyError, ValueError) as error:  # the scene contradicts the action
            self.fail("precondition", f"cannot {self.name}: {error}", robot=self.robot)
            return
        pairs = self.world.colliding_pairs(world)
        if pairs:
            self.fail("collision", collision_comment(pairs) + f" (after {self.name})", robot=self.robot,
                      collisions=pairs, config=_rounded(world.joint_values(self.robot)) if self.robot else None)
            return
        seg = segment(self.path, self.kind, self.robot, (), world, self.name, events=diff_states(state.world, world))
        yield Outcome(state.with_world(world), (seg,))
