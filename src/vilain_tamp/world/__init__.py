"""The kitchen world: scene files, the MuJoCo model, UR5e kinematics, collision checks, camera.

Modules (one idea each): `pose` (4x4 transforms), `scene` (scene files), `robots` (what a UR5e
with gripper is), `kinematics` (closed-form FK/IK), `model` (MjSpec build), `state` (immutable
WorldState), `collision` (checker and allowed-collision matrix), `gl` (offscreen GL backend),
`mjsync` (a WorldState written into MuJoCo's MjData), `camera` (camera frames: RGB, depth,
segmentation, boxes), `annotate` (boxes drawn on images), `events` (scene changes as data),
`sweep` (how far an arm moves in a joint step).

The names in `__all__` are imported on first use, so `import vilain_tamp.world` does not load
MuJoCo; `load_scene`, `parse_scene`, `save_scene` and `scene_to_dict` are `scene.load`,
`scene.parse`, `scene.save` and `scene.to_dict`.

Importing this package sets MUJOCO_GL=egl when it is unset, before anything imports MuJoCo's
rendering, so offscreen rendering works without a display.
"""

import os

from vilain_tamp import _lazy_exports

os.environ.setdefault("MUJOCO_GL", "egl")

_EXPORTS = {
    **{name: ".scene" for name in (
        "FORMAT_VERSION", "SceneError", "Pose", "Robot", "Fixture", "Location", "Part", "Item", "Scene",
        "ITEM_SHAPES", "ITEM_KINDS", "LOCATION_KINDS", "FIXTURE_KINDS", "default_robots", "default_table",
        "example_scene_path", "list_example_scenes", "resolve_scene",
    )},
    "load_scene": ".scene:load",
    "parse_scene": ".scene:parse",
    "save_scene": ".scene:save",
    "scene_to_dict": ".scene:to_dict",
    "KitchenModel": ".model",
    "build_model": ".model",
    "WorldState": ".state",
    "initial_state": ".state",
    "UR5eKinematics": ".kinematics",
    "AllowedCollisionMatrix": ".collision",
    "CollisionChecker": ".collision",
    "CollisionPair": ".collision",
    "Camera": ".camera",
    "CameraFrame": ".camera",
    "render": ".camera",
    "save_png": ".camera",
    "save_boxes": ".camera",
    "RenderingUnavailable": ".gl",
    "SceneEvent": ".events",
    "apply_events": ".events",
    "diff_states": ".events",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
