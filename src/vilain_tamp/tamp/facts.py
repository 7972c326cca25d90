"""Symbolic facts read off a scene description: objects with their types and the initial state.

This is the one place (with `reachability.py`) that relates symbols to geometry: PDDL object
names are the scene's names, locations are the scene's placement regions. `CanNotReach`
facts are geometric and are computed in `reachability.py`, not here. Also here: which locations
are workspaces, and where each object appears in the camera image (for "the plate on the right").
"""

from __future__ import annotations

from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.world.camera_view import ImagePlace, image_place
from vilain_tamp.world.scene.types import Scene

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


def scene_workspaces(scene: Scene) -> frozenset[str]:
    """The locations where slicing happens (isWorkspace)."""
    return frozenset(location.name for location in scene.locations if location.kind in _WORKSPACE_KINDS)


def scene_image_places(scene: Scene) -> dict[str, ImagePlace]:
    """Where each location (its surface centre) and item (its pose) appears in the camera image."""
    places = {loc.name: image_place((loc.centre[0], loc.centre[1], loc.surface_z)) for loc in scene.locations}
    places.update({item.name: image_place(item.pose.xyz) for item in scene.items})
    return places
