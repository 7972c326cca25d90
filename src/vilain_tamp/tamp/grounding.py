"""Problems from scenes: objects, initial facts and the true CanNotReach facts of a scene.

This is what builds the benchmark's ground-truth problems, and what the rules interpreter
would know if it were told the geometry (it is not: it learns CanNotReach from feedback).
"""

from __future__ import annotations

from typing import Iterable

from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.symbolic.problem import Problem
from vilain_tamp.tamp.facts import scene_facts, scene_objects
from vilain_tamp.tamp.reachability import cannot_reach_facts, reachability
from vilain_tamp.world.scene.types import Scene


def ground_truth_problem(
    scene: Scene,
    goal: Iterable[Literal],
    *,
    name: str,
    robots: tuple[str, ...] | None = None,
    world: MotionWorld | None = None,
) -> Problem:
    """The full problem a scene implies for a goal, with the true CanNotReach facts."""
    objects = scene_objects(scene, robots)
    init = scene_facts(scene, robots) | cannot_reach_facts(reachability(scene, world, robots))
    return Problem(name=name, domain_name="cooking", objects=objects, init=frozenset(init), goal=tuple(goal))
