"""What phrasing an instruction needs to know of a scene, from a scene or from a generator's layout.

Objects and their kinds, where each item stands, where things appear in the camera image (for
"the plate on the right"), the workspaces, and each object's category from the domain knowledge
("the fruit"). The same record feeds the reader (`reading_inputs`), so a phrasing and its reading
see one scene.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.tamp.facts import scene_image_places, scene_objects, scene_workspaces
from vilain_tamp.world.camera_view import TABLE_Z, ImagePlace, image_place
from vilain_tamp.world.scene.types import Scene

__all__ = ["Setting"]


@dataclass(frozen=True)
class Setting:
    """A scene as phrasing sees it."""

    objects: Mapping[str, str]  # name -> PDDL type
    locations_of_items: Mapping[str, str]
    places: Mapping[str, ImagePlace]
    workspaces: frozenset[str] = frozenset({"cutting_board"})
    categories: Mapping[str, str] = field(default_factory=dict)  # object -> "fruit", "vegetable"

    @staticmethod
    def of_scene(scene: Scene, knowledge: DomainKnowledge | None = None,
                 robots: Sequence[str] | None = None) -> "Setting":
        objects = scene_objects(scene, tuple(robots) if robots is not None else None)
        return Setting(objects, {item.name: item.on for item in scene.items if item.on in objects},
                       scene_image_places(scene), scene_workspaces(scene), _categories(objects, knowledge))

    @staticmethod
    def of_layout(locations: Mapping[str, tuple[float, float]], items: Mapping[str, tuple[str, str, tuple[float, float]]],
                  knowledge: DomainKnowledge | None = None, robots: Sequence[str] = ("a_bot", "b_bot"),
                  workspaces: frozenset[str] = frozenset({"cutting_board"})) -> "Setting":
        """A layout before its scene is built: location centres, and items as name -> (kind, on, (x, y))."""
        objects = {robot: "robot" for robot in robots}
        objects.update({name: "location" for name in locations})
        objects.update({name: "tool" if kind == "tool" else "food" for name, (kind, _, _) in items.items()})
        places = {name: image_place((x, y, TABLE_Z)) for name, (x, y) in locations.items()}
        places.update({name: image_place((x, y, TABLE_Z)) for name, (_, _, (x, y)) in items.items()})
        return Setting(objects, {name: on for name, (_, on, _) in items.items()}, places,
                       workspaces & set(locations), _categories(objects, knowledge))

    def reading_inputs(self) -> dict:
        """Keyword arguments of `parse_goal` for this scene (besides the instruction and knowledge)."""
        return {"objects": self.objects, "scene_locations_of_items": self.locations_of_items,
                "places": self.places, "workspaces": self.workspaces}

    def of_kind(self, kind: str) -> list[str]:
        return [name for name, of in self.objects.items() if of == kind]


def _categories(objects: Mapping[str, str], knowledge: DomainKnowledge | None) -> dict[str, str]:
    if knowledge is None:
        return {}
    found = {}
    for name in objects:
        entry = knowledge.objects.get(name)
        if entry is not None and entry.category:
            found[name] = entry.category.lower()
    return found
