"""What the camera sees around the kitchen: floor, back wall, lights, and the camera itself.

All of it is decoration: it never collides and carries no segmentation label. The camera's pose
and field of view are world/camera_view.py's, which says where things appear without MuJoCo.
"""

from __future__ import annotations

import mujoco

from vilain_tamp.world.camera_view import CAMERA_EYE, CAMERA_FOVY, CAMERA_NAME, CAMERA_TARGET
from vilain_tamp.world.model.geoms import VISUAL_GROUP
from vilain_tamp.world.pose import look_at, quat_from_matrix

__all__ = ["CAMERA_NAME", "CAMERA_EYE", "CAMERA_TARGET", "CAMERA_FOVY", "add_camera", "add_decor"]


def add_decor(spec: mujoco.MjSpec) -> None:
    """Floor, back wall and lights: visual only, never collide, not labelled."""
    floor_tex = spec.add_texture(
        name="floor_tex", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.52, 0.50, 0.47], rgb2=[0.45, 0.43, 0.40], width=256, height=256,
    )
    floor_mat = spec.add_material(name="floor_mat", texrepeat=[6, 6], reflectance=0.05)
    floor_mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = floor_tex.name
    floor = spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[4, 4, 0.05], material="floor_mat")
    floor.contype = 0
    floor.conaffinity = 0
    floor.group = VISUAL_GROUP
    for name, pos, size, rgba in (
        ("wall", [-1.3, 0, 1.4], [0.02, 3.0, 1.4], [0.86, 0.84, 0.78, 1]),
        ("wall_tiles", [-1.275, 0, 1.15], [0.005, 1.5, 0.25], [0.70, 0.78, 0.80, 1]),
    ):
        wall = spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, pos=pos, size=size, rgba=rgba)
        wall.contype = 0
        wall.conaffinity = 0
        wall.group = VISUAL_GROUP
    spec.worldbody.add_light(name="key", pos=[1.2, -0.8, 3.0], dir=[-0.45, 0.3, -1.0], diffuse=[0.55, 0.55, 0.55], specular=[0.15, 0.15, 0.15], castshadow=True)
    spec.worldbody.add_light(name="fill", pos=[1.5, 1.2, 2.5], dir=[-0.5, -0.4, -0.8], diffuse=[0.30, 0.30, 0.30], specular=[0, 0, 0], castshadow=False)
    spec.visual.headlight.ambient = [0.30, 0.30, 0.30]
    spec.visual.headlight.diffuse = [0.25, 0.25, 0.25]
    spec.visual.headlight.specular = [0.05, 0.05, 0.05]
    spec.visual.quality.shadowsize = 4096
    spec.visual.quality.offsamples = 4


def add_camera(spec: mujoco.MjSpec) -> None:
    """The observation camera CAMERA_NAME at CAMERA_EYE, looking at CAMERA_TARGET."""
    T = look_at(CAMERA_EYE, CAMERA_TARGET)
    spec.worldbody.add_camera(name=CAMERA_NAME, pos=list(T[:3, 3]), quat=list(quat_from_matrix(T[:3, :3])), fovy=CAMERA_FOVY)
