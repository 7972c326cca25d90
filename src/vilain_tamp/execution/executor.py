"""Adaptive execution of a verified plan in physics (paper Section V-D).

The plan is segmented into (A) groups of trackable motions and (B) skills (segmentation.py).
The world is observed through the camera at the start, after every action (where the action's
effects are checked) and again whenever a disturbance intervened. Before each (A) action, if an
object the camera sees (or an arm) deviates from where the plan expects it beyond the
tolerances, the rest of that (A) group is replanned from the observed state with the same
symbolic actions (`tamp.solve.realise_plan`); a failed replan, a contradicted effect or a skill
that misses its end pose halts execution with a structured failure. (B) skills run one at a
time and are never replanned. Success is judged on the simulator's final state: every goal
literal evaluated geometrically (effects.py, belief.py).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.execution.disturb import NO_DISTURBANCES, DisturbanceEvent, Disturbances, gaussian_offset, horizontal
from vilain_tamp.execution.effects import ExecutionFailure, effect_violations, goal_judgements
from vilain_tamp.execution.feedback import execution_feedback
from vilain_tamp.execution.physics_model import PhysicsModel, build_physics_model
from vilain_tamp.execution.records import Deviation, ExecutionRecord, ReplanRecord
from vilain_tamp.execution.run_action import ActionRunner
from vilain_tamp.execution.segmentation import TRACKABLE, segment_plan
from vilain_tamp.execution.simulator import Simulator
from vilain_tamp.execution.trajectory import ActionProgram, action_programs
from vilain_tamp.motion.core import Segment
from vilain_tamp.perception.belief import observed_state, physical_state
from vilain_tamp.perception.pose_reading import PoseEstimator, yaw_period
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import yaw_of
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState, initial_state

__all__ = ["ExecutionSettings", "Executor", "execute_plan"]


@dataclass(frozen=True)
class ExecutionSettings:
    adaptive: bool = True
    seed: int = 0
    disturb: Disturbances = NO_DISTURBANCES
    position_tolerance: float = 0.01  # m an object may be off before its group is replanned
    yaw_tolerance: float = 0.15  # rad (objects whose yaw is observable)
    joint_tolerance: float = 0.02  # rad an arm may stand off the plan's start
    budget: TampBudget = field(default_factory=TampBudget)  # counted budgets; its times are safety limits
    settle_s: float = 0.5  # physics settles this long before execution starts


class Executor:
    """Executes plans of one scene (the physics model and the camera are made once)."""

    def __init__(self, scene: Scene, domain: Domain | None = None, cache: KitchenCache | None = None,
                 physics: PhysicsModel | None = None, perception: PoseEstimator | None = None) -> None:
        self.scene = scene
        self.domain = domain or load_domain()
        self.cache = cache or KitchenCache()
        self.physics = physics or build_physics_model(scene)
        self.perception = perception or PoseEstimator(self.physics)
        self.frame_hook: Callable[[Simulator], None] | None = None
        self.frame_period = math.inf
        self.last_belief: WorldState | None = None

    def run(self, steps: Sequence[PlanStep], trajectories: Sequence[Segment], goal: Sequence[Literal] = (),
            settings: ExecutionSettings = ExecutionSettings()) -> ExecutionRecord:
        began = time.perf_counter()
        steps = [PlanStep(s.action.lower(), tuple(a.lower() for a in s.args)) for s in steps]
        world = self.cache.world(self.scene)
        start = initial_state(world.model, self.scene)
        programs = action_programs(steps, trajectories, start)
        plan_segments = segment_plan(steps)
        rec = ExecutionRecord([str(s) for s in steps], [g.describe(steps) for g in plan_segments], settings.adaptive,
                              settings.seed, settings.disturb.to_dict())
        run = _Run(self, settings, rec, programs, steps)
        run.start()
        for group in plan_segments:
            if not run.group(group.kind, group.positions):
                break
        run.finish(goal)
        self.last_belief = rec.final_belief = run.belief  # the world as last observed, for a task-level correction
        rec.wall_time_s = round(time.perf_counter() - began, 4)
        return rec


class _Run:
    """The state of one execution (one simulator, one seeded generator)."""

    def __init__(self, executor: Executor, settings: ExecutionSettings, rec: ExecutionRecord,
                 programs: list[ActionProgram], steps: list[PlanStep]) -> None:
        self.ex, self.settings, self.rec = executor, settings, rec
        self.programs, self.steps = programs, steps
        self.rng = np.random.default_rng(settings.seed)
        self.sim = Simulator(executor.physics)
        self.sim.frame_hook, self.sim.frame_period = executor.frame_hook, executor.frame_period
        self.runner = ActionRunner(self.sim, self.rng, settings.disturb.grasp_slip, settings.disturb.slice_shift)
        self.belief: WorldState = programs[0].expected_before if programs else initial_state(
            executor.cache.world(executor.scene).model, executor.scene)
        self.times = {"observe_s": 0.0, "replan_s": 0.0, "physics_s": 0.0}
        self.fresh = False  # the last observation still shows the world as it is

    # ------------------------------------------------------------------ phases
    def start(self) -> None:
        noise = self.settings.disturb.pose_noise
        poses = {}
        for item in self.ex.scene.items:
            T = item.pose.matrix()
            if item.kind != "food":  # a tool stands in its holder's slot, where the slot puts it
                poses[item.name] = T
                continue
            offset = gaussian_offset(self.rng, noise)
            T[:3, 3] += offset
            poses[item.name] = T
            if noise > 0:
                self.rec.disturbance_events.append(DisturbanceEvent(
                    "pose_noise", item.name, 0.0, {"offset_m": [round(float(v), 4) for v in offset[:2]]}))
        self.sim.reset(poses)
        self._physics(lambda: self.sim.run_for(self.settings.settle_s))
        self.look("start")

    def look(self, label: str) -> None:
        began = time.perf_counter()
        beliefs = {n: self.belief.object_pose(n) for n in self.belief.present if self.belief.attached_to(n) is None}
        obs = self.ex.perception.observe(self.sim, label, beliefs, depth_noise=self.settings.disturb.obs_noise,
                                         rng=self.rng)
        self.rec.observations.append(obs)
        self.belief = observed_state(self.belief, self.sim, obs)
        self.times["observe_s"] += time.perf_counter() - began
        self.fresh = True

    def group(self, kind: str, positions: Sequence[int]) -> bool:
        for position in positions:
            self._disturb_before(position)
            if not self.fresh:
                self.look(f"before step {position}")
            if kind == TRACKABLE and self.settings.adaptive and not self._maybe_replan(position, positions):
                return False
            if not self._execute(position):
                return False
        return True

    def finish(self, goal: Sequence[Literal]) -> None:
        if not self.fresh:
            self.look("end")
        truth = physical_state(self.belief, self.sim)
        self.rec.goal = goal_judgements(goal, truth, self.sim)
        if self.rec.failures:
            self.rec.feedback = execution_feedback(self.rec.failures[0], self.steps)
        reached = all(g["holds"] is not False for g in self.rec.goal)
        self.rec.success = reached and not self.rec.failures and self.rec.stopped_at is None
        self.rec.sim_time_s = round(self.sim.time, 4)
        self.rec.time = {k: round(v, 4) for k, v in self.times.items()}

    # ------------------------------------------------------------------ pieces
    def _physics(self, fn: Callable[[], object]) -> None:
        began = time.perf_counter()
        fn()
        self.times["physics_s"] += time.perf_counter() - began

    def _execute(self, position: int) -> bool:
        program = self.programs[position - 1]
        began = time.perf_counter()
        result = self.runner.run(program)
        self.times["physics_s"] += time.perf_counter() - began
        self.rec.stages += result.stages
        self.rec.grasps += result.grasps
        self.rec.disturbance_events += result.disturbances
        self.rec.executed_positions.append(position)
        self.belief = program.expected_after
        self.fresh = False
        if result.failure is not None:
            return self._halt(result.failure)
        self.look(f"after step {position}")
        failures, checks = effect_violations(self.ex.domain, program.step, position, self.belief, self.sim)
        self.rec.effect_checks += [{"position": position, **c} for c in checks]
        if failures:
            self.rec.failures += failures
            self.rec.stopped_at = position
            return False
        return True

    def _halt(self, failure: ExecutionFailure) -> bool:
        self.rec.failures.append(failure)
        self.rec.stopped_at = failure.position
        return False

    def _disturb_before(self, position: int) -> None:
        d = self.settings.disturb
        if (d.move <= 0 and not d.move_to) or position != d.move_at:
            return
        name = d.move_object or _manipulated(self.steps[position - 1], self.sim.present())
        if name is None or name not in self.sim.present() or any(any(self.sim.finger_contacts(r, name)) for r in self.sim.robots):
            self.rec.disturbance_events.append(DisturbanceEvent("move", str(name), self.sim.time, {"skipped": True}))
            return
        T = self.sim.object_pose(name)
        offset = horizontal(self.rng, d.move) if not d.move_to else self._offset_to(name, T, d.move_to)
        if offset is None:
            self.rec.disturbance_events.append(DisturbanceEvent("move", name, self.sim.time,
                                                                {"skipped": True, "move_to": d.move_to}))
            return
        T[:3, 3] += offset
        T[2, 3] += 0.002  # set it down just above where it stood
        self.sim.place(name, T)
        self._physics(lambda: self.sim.run_for(0.4))
        self.rec.disturbance_events.append(DisturbanceEvent(
            "move", name, round(self.sim.time, 4), {"offset_m": [round(float(v), 4) for v in offset[:2]],
                                                    "before_step": position}))
        self.fresh = False

    def _offset_to(self, name: str, T: np.ndarray, location: str) -> np.ndarray | None:
        """The offset that stands `name` at the middle of `location` (None if there is no such place)."""
        scene = self.ex.scene
        if location not in scene.location_names:
            return None
        target = scene.location(location)
        support = self.belief.support_of(name)
        here = scene.location(support).surface_z if support in scene.location_names else T[2, 3]
        return np.array([target.centre[0] - T[0, 3], target.centre[1] - T[1, 3], target.surface_z - here])

    def _deviations(self, program: ActionProgram) -> list[Deviation]:
        expected, seen = program.expected_before, self.belief
        out = []
        for name in sorted(expected.present & seen.present):
            if expected.attached_to(name) is not None or seen.attached_to(name) is not None:
                continue
            a, b = expected.object_pose(name), seen.object_pose(name)
            distance = float(np.linalg.norm(a[:3, 3] - b[:3, 3]))
            period = yaw_period(self.ex.physics, name)
            dyaw = None if period is None else abs((yaw_of(b) - yaw_of(a) + period / 2) % period - period / 2)
            if distance > self.settings.position_tolerance or (dyaw is not None and dyaw > self.settings.yaw_tolerance):
                out.append(Deviation(name, _xyz(a), _xyz(b), round(distance, 5), None if dyaw is None else round(dyaw, 4)))
        for robot in self.sim.robots:
            q_plan, q_now = expected.joint_values(robot), seen.joint_values(robot)
            jump = float(np.max(np.abs(q_plan - q_now)))
            if jump > self.settings.joint_tolerance:
                out.append(Deviation(robot, [round(float(v), 4) for v in q_plan], [round(float(v), 4) for v in q_now],
                                     round(jump, 5)))
        return out

    def _maybe_replan(self, position: int, group: Sequence[int]) -> bool:
        program = self.programs[position - 1]
        deviations = self._deviations(program)
        if not deviations:
            return True
        rest = [p for p in group if p >= position]
        began = time.perf_counter()
        sub_steps = [self.steps[p - 1] for p in rest]
        start = self.belief
        result = realise_plan(sub_steps, self.ex.scene, self.settings.budget, start=start, cache=self.ex.cache)
        spent = time.perf_counter() - began
        self.times["replan_s"] += spent
        replan = ReplanRecord(position, rest, deviations, result.success, round(spent, 4), len(result.trajectories),
                              result.feedback)
        self.rec.replans.append(replan)
        if not result.success:
            summary = result.feedback.summary if result.feedback else "no motion plan"
            return self._halt(ExecutionFailure(str(self.steps[position - 1]), position,
                                               "a motion plan from the observed state", summary, reason=FailureKind.REPLAN_FAILED,
                                               replan_feedback=replan.feedback))
        new = action_programs(sub_steps, result.trajectories, start, first_position=position)
        for p, prog in zip(rest, new):
            self.programs[p - 1] = prog
        return True


def _xyz(T: np.ndarray) -> list[float]:
    return [round(float(v), 4) for v in T[:3, 3]]


def _manipulated(step: PlanStep, present: set[str]) -> str | None:
    """The movable object a plan step acts on (the slices, for serving)."""
    for arg in step.args[1:]:
        if arg in present:
            return arg
        if slices_name(arg) in present:
            return slices_name(arg)
    return None


def execute_plan(scene: Scene, steps: Sequence[PlanStep], trajectories: Sequence[Segment],
                 goal: Sequence[Literal] = (), settings: ExecutionSettings = ExecutionSettings(),
                 cache: KitchenCache | None = None) -> ExecutionRecord:
    """Execute a verified plan once (a fresh executor; see `Executor` to reuse the models)."""
    return Executor(scene, cache=cache).run(steps, trajectories, goal, settings)
