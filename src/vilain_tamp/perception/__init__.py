"""Perception: what the camera says about the scene, between the kitchen world and those who plan on it.

Modules (one idea each): `observation` (what the interpreter is shown: the image, where it came
from, the scene, the arms), `camera_geometry` (the front camera's pinhole model: pixels with depth
to world points), `perceived_scene` (the planning scene with item positions from boxes and
depth), `photo_camera` (the camera an import fitted to an authors' photo) and `photo_poses`
(boxes on that photo placed in this kitchen); during execution, `pose_reading` (each object's
pose fitted to the physics camera's depth: a `PoseReading` per look), `belief` (the world state
the executor believes from it, and the physical one), `senses` (the protocols the physics model
and the simulator meet, so perception needs nothing of execution), and `observed_scene` (the
world as last observed, written as a scene). The functions `perceived_scene` and
`observed_scene` share their names with their modules, so they are not re-exported here: import
them from their modules.

It sits above `world` (rendering stays there) and below `tamp`, `execution` and `interpreter`.
The names in `__all__` are imported on first use, so `import vilain_tamp.perception` loads
neither MuJoCo nor NumPy.
"""

from vilain_tamp import _lazy_exports

_EXPORTS = {
    "IMAGE_SOURCES": ".observation",
    "ImageSource": ".observation",
    "Observation": ".observation",
    "CameraGeometry": ".camera_geometry",
    "PERCEIVE_SIZE": ".perceived_scene",
    "PerceivedPose": ".perceived_scene",
    "PerceivedScene": ".perceived_scene",
    "noisy_boxes": ".perceived_scene",
    "perceive": ".perceived_scene",
    "placed_scene": ".perceived_scene",
    "PhotoCamera": ".photo_camera",
    "PhotoPosition": ".photo_poses",
    "photo_positions": ".photo_poses",
    "NoSceneForm": ".observed_scene",
    "PoseEstimate": ".pose_reading",
    "PoseEstimator": ".pose_reading",
    "PoseReading": ".pose_reading",
    "PhysicsCamera": ".pose_reading",
    "observed_state": ".belief",
    "physical_state": ".belief",
    "PhysicsScene": ".senses",
    "Sensors": ".senses",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)
