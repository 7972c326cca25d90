"""Symbolic facts read off a scene description: objects with their types and the initial state.

This is the one place (with `reachability.py`) that relates symbols to geometry: PDDL object
names are the scene's names, locations are the scene's placement regions. `CanNotReach`
facts are geometric and are computed in `reachability.py`, not here.
"""

from __future__ import annotations

from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.world.scene import Scene

#: Location kinds of the scene that carry a symbolic role.
_WORKSPACE_KINDS = ("board",)
_HOLDER_KINDS = ("holder",)


def scene_objects(scene: Scene, robots: tuple[str, ...] | None = None) -> dict[str, str]:
    """PDDL objects of a scene, name -> type: robots, locations, then items (food or tool).

    `robots` restricts the arms the problem may use (a single-arm task lists one).
    """
    objects: dict[str, str] = {}
    for robot in scene.robots:
        if robots is None or robot.name in robots:
            objects[robot.name] = "robot"
    for location in scene.locations:
        objects[location.name] = "location"
    for item in scene.items:
        objects[item.name] = "tool" if item.kind == "tool" else "food"
    return objects


def scene_facts(scene: Scene, robots: tuple[str, ...] | None = None) -> set[Atom]:
    """The initial facts a scene shows, except reachability.

    At for every item on its location; isNotFree for every location that holds something;
    HandEmpty for every arm (scenes start with empty grippers); ToolHolder and isWorkspace
    from the location kinds.
    """
    facts: set[Atom] = set()
    for robot in scene.robots:
        if robots is None or robot.name in robots:
            facts.add(Atom("HandEmpty", (robot.name,)))
    locations = {loc.name for loc in scene.locations}
    for item in scene.items:
        if item.on in locations:
            facts.add(Atom("At", (item.name, item.on)))
            facts.add(Atom("isNotFree", (item.on,)))
    for location in scene.locations:
        if location.kind in _WORKSPACE_KINDS:
            facts.add(Atom("isWorkspace", (location.name,)))
        if location.kind in _HOLDER_KINDS:
            facts.add(Atom("ToolHolder", (location.name,)))
    return facts
