"""The camera frame: what the fixed kitchen camera sees, with depth, segmentation and boxes.

The interpreter's object estimator gets `rgb` (and, for evaluation, the ground-truth `boxes`).
Rendering runs offscreen on the CPU through EGL or OSMesa (see gl.py) from the model's fixed
"front" camera: in front of the table, looking at both arms.

Boxes come from the segmentation image, so they enclose the visible part of each object; an
object hidden entirely gets no box. Labels are the robot names (all links and the gripper of an
arm count as the robot), fixture, location and object names.
"""

from __future__ import annotations

import json
import weakref
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import mujoco
import numpy as np
from PIL import Image

from vilain_tamp.world.annotate import draw_boxes
from vilain_tamp.world.gl import RenderingUnavailable, create_context
from vilain_tamp.world.mjsync import StateWriter
from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.model.ref import HoldsModelWeakly
from vilain_tamp.world.model.scenery import CAMERA_NAME
from vilain_tamp.world.state import WorldState

__all__ = [
    "CameraFrame",
    "Camera",
    "render",
    "save_png",
    "save_boxes",
    "boxes_from_segmentation",
    "DEFAULT_SIZE",
    "RenderingUnavailable",
]

DEFAULT_SIZE = (1280, 720)
MAX_SIZE = (4096, 4096)
_MIN_PIXELS = 3  # fewer visible pixels than this and an object counts as not visible


@dataclass(frozen=True, eq=False)
class CameraFrame:
    """One camera frame: RGB (boxes drawn if asked), metric depth, per-pixel labels, boxes."""

    rgb: np.ndarray  # H x W x 3 uint8
    depth: np.ndarray  # H x W float32, metres along the optical axis; far plane where nothing is
    segmentation: np.ndarray  # H x W int32, index into `labels`, -1 for background
    labels: tuple[str, ...]
    boxes: list[tuple[str, list[float]]]  # (label, [xmin, ymin, xmax, ymax]) normalised to [0, 1]
    annotated: bool = False

    @property
    def size(self) -> tuple[int, int]:
        """(width, height) in pixels."""
        return int(self.rgb.shape[1]), int(self.rgb.shape[0])

    def box(self, label: str) -> list[float] | None:
        """The box of `label`, or None if it is not visible."""
        for name, box in self.boxes:
            if name == label:
                return box
        return None

    def boxes_json(self) -> list[list]:
        """Boxes as the JSON list `[[label, [xmin, ymin, xmax, ymax]], ...]`."""
        return [[label, list(box)] for label, box in self.boxes]


def boxes_from_segmentation(segmentation: np.ndarray, labels: Sequence[str], min_pixels: int = _MIN_PIXELS) -> list[tuple[str, list[float]]]:
    """Tight normalised boxes of every label with at least `min_pixels` pixels, in label order."""
    height, width = segmentation.shape
    n = len(labels)
    shifted = segmentation.astype(np.int64) + 1  # 0 = background
    counts = np.bincount(shifted.ravel(), minlength=n + 1)
    rows = np.zeros((n + 1, height), dtype=bool)
    cols = np.zeros((n + 1, width), dtype=bool)
    rows[shifted, np.arange(height)[:, None]] = True
    cols[shifted, np.arange(width)[None, :]] = True
    boxes = []
    for index, label in enumerate(labels):
        if counts[index + 1] < min_pixels:
            continue
        ys = np.flatnonzero(rows[index + 1])
        xs = np.flatnonzero(cols[index + 1])
        box = [xs[0] / width, ys[0] / height, (xs[-1] + 1) / width, (ys[-1] + 1) / height]
        boxes.append((label, [round(float(v), 5) for v in box]))
    return boxes


def _check_size(size: Sequence[int]) -> tuple[int, int]:
    width, height = (int(v) for v in size)
    if not (16 <= width <= MAX_SIZE[0] and 16 <= height <= MAX_SIZE[1]):
        raise ValueError(f"image size must be between 16x16 and {MAX_SIZE[0]}x{MAX_SIZE[1]}, got {width}x{height}")
    return width, height


class Camera(HoldsModelWeakly):
    """An offscreen renderer of one KitchenModel at one image size (reuse it: set-up costs ~0.1 s)."""

    def __init__(self, model: KitchenModel, size: Sequence[int] = DEFAULT_SIZE, camera: str = CAMERA_NAME) -> None:
        self._hold_model(model)  # weakly: see world/model/ref.py
        self.width, self.height = _check_size(size)
        m = model.mj
        self._camera_id = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self._camera_id < 0:
            raise KeyError(f"no camera {camera!r} in the model")
        self._gl = create_context()
        # the offscreen framebuffer is sized from the model when the MjrContext is made
        m.vis.global_.offwidth = max(int(m.vis.global_.offwidth), self.width)
        m.vis.global_.offheight = max(int(m.vis.global_.offheight), self.height)
        self._context = mujoco.MjrContext(m, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._scene = mujoco.MjvScene(m, maxgeom=4000)
        self._option = mujoco.MjvOption()
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = self._camera_id
        self._data = mujoco.MjData(m)
        self._rect = mujoco.MjrRect(0, 0, self.width, self.height)
        extent = float(m.stat.extent)
        self._near = float(m.vis.map.znear) * extent
        self._far = float(m.vis.map.zfar) * extent

    def render(self, state: WorldState, annotate: bool = False) -> CameraFrame:
        """Render `state`: RGB, depth, segmentation and the visible objects' boxes."""
        m, d = self.model.mj, self._data
        self._gl.make_current()
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._write(state, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_camlight(m, d)
        mujoco.mjv_updateScene(m, d, self._option, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self._scene)

        rgb = np.empty((self.height, self.width, 3), dtype=np.uint8)
        depth_raw = np.empty((self.height, self.width), dtype=np.float32)
        mujoco.mjr_render(self._rect, self._scene, self._context)
        mujoco.mjr_readPixels(rgb, depth_raw, self._rect, self._context)

        flags = self._scene.flags
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = 1
        flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 1
        try:
            ids = np.empty((self.height, self.width, 3), dtype=np.uint8)
            mujoco.mjr_render(self._rect, self._scene, self._context)
            mujoco.mjr_readPixels(ids, None, self._rect, self._context)
        finally:
            flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = 0
            flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 0

        rgb = np.ascontiguousarray(np.flipud(rgb))
        depth = self._linear_depth(np.flipud(depth_raw))
        segmentation = self._labels_of(np.flipud(ids))
        boxes = boxes_from_segmentation(segmentation, self.model.labels)
        if annotate:
            rgb = draw_boxes(rgb, boxes)
        return CameraFrame(rgb, depth, segmentation, self.model.labels, boxes, annotate)

    def _write(self, state: WorldState, data: mujoco.MjData) -> None:
        """Put what is to be rendered into `data` (the writer is made per call: one kept would hold the model)."""
        StateWriter(self.model).write(state, data)

    def _linear_depth(self, raw: np.ndarray) -> np.ndarray:
        """OpenGL depth-buffer values (0 at the near plane, 1 at the far plane) to metres."""
        near, far = self._near, self._far
        z = raw.astype(np.float64)
        return (near * far / (far - z * (far - near))).astype(np.float32)

    def _labels_of(self, ids: np.ndarray) -> np.ndarray:
        """Per-pixel segment colours -> index into model.labels (-1: background or unlabelled)."""
        code = ids[:, :, 0].astype(np.int64) + (ids[:, :, 1].astype(np.int64) << 8) + (ids[:, :, 2].astype(np.int64) << 16)
        ngeom = self._scene.ngeom
        lookup = np.full(ngeom + 2, -1, dtype=np.int32)
        geom_body = self.model.geom_body
        body_label = self.model.body_label
        geoms = self._scene.geoms
        for k in range(ngeom):
            g = geoms[k]
            if g.segid < 0 or g.objtype != mujoco.mjtObj.mjOBJ_GEOM or g.objid < 0:
                continue
            if g.segid + 1 < len(lookup):
                lookup[g.segid + 1] = body_label[geom_body[g.objid]]
        code = np.clip(code, 0, len(lookup) - 1)
        return lookup[code]


_CAMERAS: "weakref.WeakKeyDictionary[KitchenModel, dict[tuple[int, int], Camera]]" = weakref.WeakKeyDictionary()


def render(model: KitchenModel, state: WorldState, size: Sequence[int] = DEFAULT_SIZE, annotate: bool = False) -> CameraFrame:
    """Render `state` from the fixed front camera (renderers are cached per model and size)."""
    key = _check_size(size)
    per_model = _CAMERAS.setdefault(model, {})
    camera = per_model.get(key)
    if camera is None:
        camera = Camera(model, key)
        per_model[key] = camera
    return camera.render(state, annotate=annotate)


def save_png(image: np.ndarray, path: str | Path) -> None:
    """Write an H x W x 3 uint8 image as PNG."""
    Image.fromarray(np.ascontiguousarray(image)).save(str(path), format="PNG")


def save_boxes(boxes: Sequence[tuple[str, Sequence[float]]], path: str | Path) -> None:
    """Write boxes as JSON `[[label, [xmin, ymin, xmax, ymax]], ...]`, one box a line."""
    lines = [json.dumps([label, [float(v) for v in box]]) for label, box in boxes]
    text = "[\n" + ",\n".join("  " + line for line in lines) + "\n]\n" if lines else "[]\n"
    Path(path).write_text(text, encoding="utf-8")
