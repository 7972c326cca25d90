"""Learned skills as black boxes (paper IV-B, mock stages): the skill's object-centric start and
end poses must be reachable and collision-free; the trajectory between them is a placeholder,
checked by the same validator as every other motion.
"""

from __future__ import annotations

from typing import Callable, Iterable, Iterator

import numpy as np

from vilain_tamp.contract.failures import collision_comment
from vilain_tamp.motion.core import InterfaceState, Outcome, SearchContext, Stage
from vilain_tamp.motion.stages import SceneEdit, _cost, _nearest_ik, segment
from vilain_tamp.motion.world_view import MotionWorld

#: `poses(state, world)`: the skill's (start TCP, end TCP, label) candidates, best first
SkillPoseSource = Callable[[InterfaceState, MotionWorld], Iterable[tuple[np.ndarray, np.ndarray, str]]]


class SkillPoses(Stage):
    """A learned skill as a black box: its object-centric start and end poses must be reachable
    and collision-free; the trajectory between them is a placeholder (paper IV-B, mock stages).

    `poses(state, world)` yields (start_tcp, end_tcp, label). Outcome properties: goal_q (start
    configuration, for the transit) and skill_end_q.
    """

    type_name = "SkillPoses"

    def __init__(self, name: str, world: MotionWorld, robot: str, poses: SkillPoseSource, objects: tuple[str, ...],
                 edit: SceneEdit | None = None, max_solutions: int = 2) -> None:
        super().__init__(name)
        self.world, self.robot, self.poses, self.objects, self.edit = world, robot, poses, objects, edit
        self.max_solutions = max_solutions

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        kin = self.world.kinematics(self.robot)
        world = state.world
        skill_world = self.edit(world) if self.edit else world
        q_now = world.joint_values(self.robot)
        found = 0
        any_pose = False
        for start, end, label in self.poses(state, self.world):
            any_pose = True
            for q_start in kin.ik(start, q_ref=q_now):
                pairs = self.world.colliding_pairs(world.with_joints(self.robot, q_start))
                if pairs:
                    self.fail("skill_pose_infeasible", "start pose: " + collision_comment(pairs) + f" ({label})",
                              robot=self.robot, objects=self.objects, collisions=pairs)
                    continue
                q_end = _nearest_ik(kin, end, q_start, max_jump=1.0)
                if q_end is None:
                    self.fail("skill_pose_infeasible", f"end pose out of reach of {self.robot} ({label})",
                              robot=self.robot, objects=self.objects)
                    continue
                hit = self.world.first_collision(skill_world, self.robot, [q_start, q_end])
                if hit is not None:
                    pairs = hit[1]
                    self.fail("skill_pose_infeasible", "skill motion: " + collision_comment(pairs) + f" ({label})",
                              robot=self.robot, objects=self.objects, collisions=pairs)
                    continue
                found += 1
                yield Outcome(state.with_properties(goal_q=q_start, skill_end_q=q_end, label=label),
                              cost=0.01 * _cost(q_now, q_start))
                if found >= self.max_solutions:
                    return
                break  # one IK branch per pose: the next pose is a more different choice
            else:
                if not kin.ik(start, q_ref=q_now):
                    self.fail("skill_pose_infeasible", f"start pose out of reach of {self.robot} ({label})",
                              robot=self.robot, objects=self.objects)
        if not any_pose:
            self.fail("skill_pose_infeasible", "no start pose for the skill", robot=self.robot, objects=self.objects)


class ExecuteSkill(Stage):
    """The placeholder trajectory of a learned skill: joint interpolation to skill_end_q,
    checked by the same validator as every other motion."""

    type_name = "LearnedSkill"

    def __init__(self, name: str, world: MotionWorld, robot: str, edit: SceneEdit | None = None) -> None:
        super().__init__(name)
        self.world, self.robot, self.edit = world, robot, edit

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        world = self.edit(state.world) if self.edit else state.world
        q0 = world.joint_values(self.robot)
        path = [np.array(q0), np.asarray(state.prop("skill_end_q"), float)]
        hit = self.world.first_collision(world, self.robot, path)
        if hit is not None:
            self.fail("collision", collision_comment(hit[1]) + " (during the skill)", robot=self.robot, collisions=hit[1])
            return
        seg = segment(self.path, "skill", self.robot, path, world, "learned skill (placeholder trajectory)")
        yield Outcome(state.with_world(world.with_joints(self.robot, path[-1])), (seg,))
