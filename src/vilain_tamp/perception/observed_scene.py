"""The world as the camera last saw it, written as a scene: the new initial state of a task-level
correction after execution failed (paper Section V-D: the observed state replaces the planned one).

Every item stands where it was observed, on the support it was observed on. A world that a scene
file cannot describe (an object in a hand, slices the slicing skill made, an item gone) has no such
form, and the reason is given instead; so is one the scene reader refuses (two objects observed
inside each other).
"""

from __future__ import annotations

import math
from dataclasses import replace

from vilain_tamp.world.scene.io import to_dict
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import Pose, Scene, SceneError
from vilain_tamp.world.state import WorldState

__all__ = ["NoSceneForm", "observed_scene"]


class NoSceneForm(ValueError):
    """The observed world cannot be written as a scene (the message says why)."""


def observed_scene(scene: Scene, state: WorldState) -> Scene:
    """`scene` with every item moved to where `state` has it; NoSceneForm if there is no such scene."""
    names = {item.name for item in scene.items}
    made = sorted(name for name in state.present if name not in names)
    if made:
        raise NoSceneForm(f"the world holds {', '.join(made)}, made during execution, which a scene file cannot describe")
    items = []
    for item in scene.items:
        if not state.is_present(item.name):
            raise NoSceneForm(f"the {item.name} is no longer in the world")
        holder = state.attached_to(item.name)
        if holder is not None:
            raise NoSceneForm(f"the {item.name} is in {holder}'s hand, which a scene file cannot describe")
        T = state.object_pose(item.name)
        yaw = math.atan2(float(T[1, 0]), float(T[0, 0]))
        x, y, z = (round(float(v), 5) for v in T[:3, 3])
        pose = Pose((x, y, z), round(yaw, 5))
        items.append(replace(item, pose=pose, on=state.support_of(item.name) or item.on))
    try:  # the reader's checks: the observation must be a world the planner can start from
        return parse(to_dict(replace(scene, items=tuple(items))), f"{scene.name} as observed")
    except SceneError as error:
        raise NoSceneForm(f"the observed world is not a valid scene: {error}") from None
