"""Offscreen pictures of world states with what a person needs to see drawn into the scene.

The observation camera (world/camera.py) renders what a vision model is shown; a page wants
more: a see-through "ghost" of a gripper where it should have gone, the colliding pair
tinted, dots where they touch, labels beside the objects, and a crop around what matters.
Ghosts and tints are added to MuJoCo's scene after `mjv_updateScene`, so the model is never
edited. Rendering uses the same offscreen GL context as the camera (EGL or OSMesa).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field
from typing import Sequence

import mujoco
import numpy as np
from PIL import Image, ImageDraw, ImageFont

from vilain_tamp.world.gl import create_context
from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.model.ref import HoldsModelWeakly
from vilain_tamp.world.model.scenery import CAMERA_NAME
from vilain_tamp.world.state import WorldState

__all__ = ["Ghost", "Picture", "SceneRenderer", "crop_box", "draw_labels", "renderer_for"]

GHOST_RGBA = (0.15, 0.75, 1.0, 0.32)
HIT_RGBA = (1.0, 0.1, 0.1, 1.0)
OTHER_HIT_RGBA = (1.0, 0.55, 0.0, 0.55)  # mixed: a table stays a table


@dataclass(frozen=True)
class Ghost:
    """A see-through copy of some bodies' geoms, moved rigidly by `delta` (world frame)."""

    bodies: tuple[str, ...]
    delta: np.ndarray
    rgba: tuple[float, float, float, float] = GHOST_RGBA


@dataclass
class Picture:
    """A rendered frame and where the labelled points fell in it (pixels)."""

    rgb: np.ndarray
    points: list[tuple[float, float]] = field(default_factory=list)


class SceneRenderer(HoldsModelWeakly):
    """Renders states of one model from the front camera at one size (reuse: set-up is costly).

    `shadows` costs several times a plain frame on a CPU renderer; animations go without.
    """

    def __init__(self, model: KitchenModel, size: Sequence[int], shadows: bool = False) -> None:
        self._hold_model(model)  # weakly: see world/model/ref.py
        self.width, self.height = int(size[0]), int(size[1])
        self.shadows = shadows
        m = model.mj
        self._gl = create_context()
        m.vis.global_.offwidth = max(int(m.vis.global_.offwidth), self.width)
        m.vis.global_.offheight = max(int(m.vis.global_.offheight), self.height)
        # no multisampling (callers downsample, which smooths edges too) and a smaller shadow map;
        # the context reads both when it is made, so the model keeps its own settings for others
        kept = int(m.vis.quality.offsamples), int(m.vis.quality.shadowsize)
        m.vis.quality.offsamples, m.vis.quality.shadowsize = 0, 2048
        try:
            self._context = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
        finally:
            m.vis.quality.offsamples, m.vis.quality.shadowsize = kept
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._scene = mujoco.MjvScene(m, maxgeom=6000)
        self._option = mujoco.MjvOption()
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, CAMERA_NAME)
        self._data = mujoco.MjData(m)
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)

    # ------------------------------------------------------------------ geometry
    def pose_data(self, state: WorldState) -> mujoco.MjData:
        """MuJoCo data holding `state` (body poses, camera pose), for positions and contacts."""
        d = StateWriter(self.model).write(state, self._data)  # made per call: a writer would hold the model
        mujoco.mj_comPos(self.model.mj, d)
        mujoco.mj_camlight(self.model.mj, d)
        return d

    def body_position(self, state: WorldState, name: str) -> tuple[float, float, float] | None:
        """Where a named body is in `state` (None for an unknown or parked one)."""
        if not self.model.has_body(name):
            return None
        d = self.pose_data(state)
        pos = d.xpos[self.model.body_id(name)]
        return None if pos[2] < -1.0 else (float(pos[0]), float(pos[1]), float(pos[2]))

    def contacts(self, state: WorldState, pairs: Sequence[Sequence[str]]) -> list[tuple[float, float, float]]:
        """Contact points in `state` between the bodies of each pair (either order)."""
        m, d = self.model.mj, self.pose_data(state)
        wanted = {frozenset((a, b)) for a, b in pairs}
        mujoco.mj_collision(m, d)
        points = []
        for k in range(d.ncon):
            contact = d.contact[k]
            a = self.model.body_name(int(self.model.geom_body[contact.geom1]))
            b = self.model.body_name(int(self.model.geom_body[contact.geom2]))
            if frozenset((a, b)) in wanted:
                points.append(tuple(float(v) for v in contact.pos))
        return points

    def project(self, points: Sequence[Sequence[float]]) -> list[tuple[float, float]]:
        """Pixel coordinates of world points in this renderer's frame (after `pose_data`)."""
        m, d = self.model.mj, self._data
        cid = self._cam.fixedcamid
        eye, R = d.cam_xpos[cid], d.cam_xmat[cid].reshape(3, 3)
        f = (self.height / 2) / math.tan(math.radians(float(m.cam_fovy[cid])) / 2)
        out = []
        for p in points:
            x, y, z = R.T @ (np.asarray(p, float) - eye)
            depth = max(-z, 1e-6)  # MuJoCo cameras look along their -z
            out.append((self.width / 2 + f * x / depth, self.height / 2 - f * y / depth))
        return out

    # ------------------------------------------------------------------ pictures
    def render(self, state: WorldState, ghosts: Sequence[Ghost] = (), tints: dict[str, tuple] | None = None,
               markers: Sequence[tuple[Sequence[float], tuple]] = (), points: Sequence[Sequence[float]] = ()) -> Picture:
        """Render `state` with ghosts, tinted bodies and marker spheres; `points` are projected."""
        m = self.model.mj
        self._gl.make_current()
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        d = self.pose_data(state)
        scene = self._scene
        mujoco.mjv_updateScene(m, d, self._option, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, scene)
        scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 1 if self.shadows else 0
        self._decorate(ghosts, tints or {}, markers)
        rgb = np.empty((self.height, self.width, 3), dtype=np.uint8)
        mujoco.mjr_render(self._rect, scene, self._context)
        mujoco.mjr_readPixels(rgb, None, self._rect, self._context)
        return Picture(np.ascontiguousarray(np.flipud(rgb)), self.project(points))

    def _decorate(self, ghosts: Sequence[Ghost], tints: dict[str, tuple], markers) -> None:
        scene, geom_body = self._scene, self.model.geom_body
        tint_ids = {self.model.body_id(n): rgba for n, rgba in tints.items() if self.model.has_body(n)}
        count = scene.ngeom
        copies: list[tuple[int, Ghost]] = []
        ghost_ids = [{self.model.body_id(n) for n in g.bodies if self.model.has_body(n)} for g in ghosts]
        for k in range(count):
            g = scene.geoms[k]
            if g.objtype != mujoco.mjtObj.mjOBJ_GEOM or g.objid < 0:
                continue
            body = int(geom_body[g.objid])
            if body in tint_ids:  # a tint with alpha < 1 is mixed into the body's own colour
                tint = np.asarray(tint_ids[body], np.float32)
                mix = float(tint[3])
                g.rgba[:3] = mix * tint[:3] + (1 - mix) * np.asarray(g.rgba[:3])
            copies += [(k, ghost) for ghost, ids in zip(ghosts, ghost_ids) if body in ids]
        for k, ghost in copies:
            if scene.ngeom >= scene.maxgeom:
                break
            source = scene.geoms[k]
            R, t = ghost.delta[:3, :3], ghost.delta[:3, 3]
            pos = R @ np.asarray(source.pos, float) + t
            mat = R @ np.asarray(source.mat, float).reshape(3, 3)
            target = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(target, int(source.type), np.asarray(source.size, float), pos, mat.ravel(),
                                np.asarray(ghost.rgba, np.float32))
            target.dataid = source.dataid
            scene.ngeom += 1
        for position, rgba in markers:
            if scene.ngeom >= scene.maxgeom:
                break
            target = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(target, int(mujoco.mjtGeom.mjGEOM_SPHERE), np.array([0.012, 0, 0]),
                                np.asarray(position, float), np.eye(3).ravel(), np.asarray(rgba, np.float32))
            scene.ngeom += 1


_RENDERERS: "weakref.WeakKeyDictionary[KitchenModel, dict]" = weakref.WeakKeyDictionary()


def renderer_for(model: KitchenModel, size: Sequence[int], shadows: bool = False) -> SceneRenderer:
    """A cached renderer per model, size and shadow setting (set-up costs a tenth of a second)."""
    key = (int(size[0]), int(size[1]), bool(shadows))
    per_model = _RENDERERS.setdefault(model, {})
    if key not in per_model:
        per_model[key] = SceneRenderer(model, key[:2], shadows)
    return per_model[key]


def crop_box(points: Sequence[tuple[float, float]], width: int, height: int, minimum: float = 0.45,
             margin: float = 0.12) -> tuple[int, int, int, int]:
    """A box of the frame's aspect around `points` (with a margin), at least `minimum` of its
    width, kept inside the frame: the region a snapshot zooms into."""
    inside = [(x, y) for x, y in points if -width <= x <= 2 * width and -height <= y <= 2 * height]
    if not inside:
        return 0, 0, width, height
    xs = [min(max(x, 0.0), width) for x, _ in inside]
    ys = [min(max(y, 0.0), height) for _, y in inside]
    aspect = width / height
    w = max(max(xs) - min(xs) + 2 * margin * width, (max(ys) - min(ys) + 2 * margin * height) * aspect,
            minimum * width)
    w = min(w, width)
    h = w / aspect
    cx = min(max((max(xs) + min(xs)) / 2, w / 2), width - w / 2)
    cy = min(max((max(ys) + min(ys)) / 2, h / 2), height - h / 2)
    return int(round(cx - w / 2)), int(round(cy - h / 2)), int(round(cx + w / 2)), int(round(cy + h / 2))


def _font(size: int) -> ImageFont.ImageFont | ImageFont.FreeTypeFont:
    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow without FreeType: the fixed bitmap font
        return ImageFont.load_default()


def draw_labels(rgb: np.ndarray, labels: Sequence[tuple[str, tuple[float, float], tuple[int, int, int]]],
                caption: str = "") -> np.ndarray:
    """Copy of `rgb` with each (text, pixel, colour) tag drawn beside its point (a dot and a
    boxed text, pushed apart so tags do not cover each other) and `caption` along the bottom."""
    image = Image.fromarray(np.ascontiguousarray(rgb))
    draw = ImageDraw.Draw(image)
    width, height = image.size
    font = _font(max(11, round(height / 26)))
    taken: list[tuple[float, float, float, float]] = []
    for text, (x, y), colour in labels:
        if not (0 <= x < width and 0 <= y < height):
            continue
        draw.ellipse([x - 3, y - 3, x + 3, y + 3], fill=colour, outline=(0, 0, 0))
        left, top, right, bottom = draw.textbbox((0, 0), text, font=font)
        tw, th = right - left + 6, bottom - top + 6
        tx, ty = min(max(x + 6, 0), width - tw), min(max(y - th - 6, 0), height - th)
        for _ in range(12):  # step down past tags already drawn
            box = (tx, ty, tx + tw, ty + th)
            if not any(box[0] < b[2] and b[0] < box[2] and box[1] < b[3] and b[1] < box[3] for b in taken):
                break
            ty = min(ty + th + 2, height - th) if ty + th + 2 <= height - th else max(ty - 3 * th, 0)
        taken.append((tx, ty, tx + tw, ty + th))
        draw.line([x, y, tx + 2, ty + th / 2], fill=colour, width=1)
        draw.rectangle([tx, ty, tx + tw, ty + th], fill=(20, 20, 24), outline=colour)
        draw.text((tx + 3 - left, ty + 3 - top), text, fill=colour, font=font)
    if caption:
        while len(caption) > 8 and draw.textlength(caption, font=font) > width - 12:
            caption = caption[:-2].rstrip("… ") + "…"
        left, top, right, bottom = draw.textbbox((0, 0), caption, font=font)
        th = bottom - top + 8
        draw.rectangle([0, height - th, width, height], fill=(20, 20, 24))
        draw.text((6 - left, height - th + 4 - top), caption, fill=(255, 255, 255), font=font)
    return np.asarray(image)
