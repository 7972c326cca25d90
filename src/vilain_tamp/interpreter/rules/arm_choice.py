"""Which arm "one arm" means: one that can reach what the goal involves, judged from the scene.

"Put the apple on the plate with one arm" does not name the arm, and a person means one that can
do it. The rules interpreter knows the scene, so it asks the motion level's own reach test
(tamp/reachability.py: a collision-free grasp and approach) for every object the goal involves:
each item of an `At` or `Served` goal where it stands now and where it should go, and whatever
stands now on a place an `At` goal needs free (the obstacle the arm must move first). The first
arm, in scene order, that reaches all of them is chosen; if none does, the one that reaches most,
and the note says what it cannot reach. The problem itself still says nothing of reach: its
`CanNotReach` facts are learnt from motion feedback as before.
"""

from __future__ import annotations

from typing import Callable, Sequence

from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.world.scene.types import Scene

__all__ = ["reach_chooser"]


def _involved(scene: Scene, goal: Sequence[Literal]) -> list[tuple[str, str]]:
    """(item, location) pairs the goal makes an arm grasp: items where they are and where they go,
    and the occupants of places an At goal needs free."""
    where = {item.name: item.on for item in scene.items}
    pairs: list[tuple[str, str]] = []

    def add(item: str, location: str | None) -> None:
        if location is not None and item in where and (item, location) not in pairs:
            pairs.append((item, location))

    for literal in goal:
        atom = literal.atom
        if atom.predicate not in ("At", "Served") or len(atom.args) != 2:
            continue
        item, place = atom.args
        add(item, where.get(item))
        add(item, place)
        if atom.predicate == "At":
            for other, at in where.items():
                if at == place and other != item:
                    add(other, at)
    return pairs


def reach_chooser(scene: Scene) -> Callable[[Sequence[str], Sequence[Literal]], tuple[str, str]]:
    """A chooser for `parse_goal(choose_arm=...)` over `scene`: (allowed robots, goal) -> (robot, why)."""

    def choose(allowed: Sequence[str], goal: Sequence[Literal]) -> tuple[str, str]:
        from vilain_tamp.motion.world_view import MotionWorld
        from vilain_tamp.tamp.reachability import check_reach
        from vilain_tamp.world.model.kitchen import build_model
        from vilain_tamp.world.state import initial_state

        pairs = _involved(scene, goal)
        if not pairs:
            return allowed[0], "the goal moves nothing, so any arm will do; took the first"
        world = MotionWorld(build_model(scene))
        start = initial_state(world.model, scene)
        items = {item.name: item for item in scene.items}
        locations = {location.name: location for location in scene.locations}
        missing: dict[str, list[str]] = {}
        for robot in allowed:
            missing[robot] = [f"the {item} at the {location}" for item, location in pairs
                              if not check_reach(world, start, robot, items[item], locations[location]).reachable]
        said = ", ".join(f"the {item} at the {location}" for item, location in pairs)
        able = [robot for robot in allowed if not missing[robot]]
        if able:
            others = [f"{robot} cannot reach {', '.join(missing[robot])}" for robot in allowed if missing[robot]]
            why = f"it reaches {said}" + (f" ({'; '.join(others)})" if others else
                                          " (so does every allowed arm; took the first)")
            return able[0], why
        best = min(allowed, key=lambda robot: len(missing[robot]))
        return best, (f"no allowed arm reaches everything the goal involves ({said}); {best} reaches most but not "
                      f"{', '.join(missing[best])}")

    return choose
