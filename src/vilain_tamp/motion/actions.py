"""A symbolic plan as a task of one container per action, built from the declared skills.

Containers are named `<action>_<index>` after the plan step; the arm is the action's robot
argument. Every container checks the step's arguments against the world first
(`SkillSpec.check_arguments`), then runs the stages its skill builds (`SkillSpec.build`), and
carries the search shortcuts of motion/search_rules.py: a signature to recognise a state seen
before, a `hopeless` test for failures no earlier choice can fix, and a `culprit` for backjumps.
"""

from __future__ import annotations

from vilain_tamp.motion.arguments import CheckArguments
from vilain_tamp.motion.containers import ActionContainer, StepRef, Task
from vilain_tamp.motion.search_rules import (
    destination_unreachable,
    grasp_culprit,
    state_signature,
    unfixable_or,
    unreachable_where_it_stood,
)
from vilain_tamp.motion.skill_spec import SkillSpec
from vilain_tamp.motion.skills import check_step, known_skill
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.state import WorldState

__all__ = ["UnknownAction", "build_action", "build_plan"]


class UnknownAction(ValueError):
    """The plan names an action no skill is declared for."""


def _spec(step: StepRef) -> SkillSpec:
    spec = known_skill(step.action)
    if spec is None:
        raise UnknownAction(f"no skill is declared for action {step.action!r} (motion/skills.py register_skill)")
    return spec


def build_action(step: StepRef, world: MotionWorld, start: WorldState | None = None) -> ActionContainer:
    """The container realising one plan step (`start`: the plan's first state, for `hopeless`)."""
    spec = _spec(step)
    checked = CheckArguments(step, check_step if spec.check_arguments is not None else None)
    action = ActionContainer(step, [checked] + list(spec.build(step, world)), type_name=spec.type_name)
    action.signature = state_signature
    geometric = None
    if spec.places_after_grasp:
        geometric = destination_unreachable()
    elif start is not None and len(step.args) > 1:
        geometric = unreachable_where_it_stood(start, step.args[1])
    action.hopeless = unfixable_or(geometric)
    return action


def build_plan(steps: list[StepRef], world: MotionWorld, start: WorldState | None = None) -> Task:
    """The whole plan as one task: each action starts where the previous ended."""
    actions = [build_action(step, world, start) for step in steps]
    for position, action in enumerate(actions):
        action.culprit = grasp_culprit(list(steps), position)
    return Task("plan", actions)
