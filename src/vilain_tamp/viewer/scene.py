"""The kitchen in viser's scene: one frame per body, its geoms as children, moved frame by frame.

Geometry is sent once; a frame of the timeline then sets only the poses of the bodies that moved
since the last one (in one batch), so playing a plan sends a few dozen small messages a frame.
Bodies parked below the floor (absent objects, slices not cut yet) are hidden. Highlighting
paints a body's geoms red (a collision pair) and restores their colours afterwards; target poses
that had no IK solution are shown as axes (x red, y green, z blue: the approach direction).
"""

from __future__ import annotations

from typing import Any, Iterable

import numpy as np

from vilain_tamp.viewer.geometry import PARKED_BELOW, BodyShapes, GeomShape, capsule_mesh
from vilain_tamp.viewer.timeline import Poses
from vilain_tamp.world.pose import to_xyz_quat

__all__ = ["HIGHLIGHT_RGB", "KitchenScene"]

HIGHLIGHT_RGB = (230, 30, 40)
ROOT = "/kitchen"


def _add_geom(scene: Any, name: str, geom: GeomShape) -> Any:
    """One geom as a viser primitive (or mesh), posed in its body's frame."""
    common: dict[str, Any] = {"position": geom.position, "wxyz": geom.wxyz}
    if geom.rgba[3] < 1.0:
        common["opacity"] = float(geom.rgba[3])
    sx, sy, sz = geom.size
    color = geom.rgb255()
    if geom.kind == "box":
        return scene.add_box(name, color=color, dimensions=(2 * sx, 2 * sy, 2 * sz), **common)
    if geom.kind == "cylinder":
        return scene.add_cylinder(name, radius=sx, height=2 * sy, color=color, **common)
    if geom.kind in ("sphere", "ellipsoid"):
        scale = (sx, sx, sx) if geom.kind == "sphere" else (sx, sy, sz)
        return scene.add_icosphere(name, radius=1.0, color=color, scale=scale, **common)
    if geom.kind == "capsule":
        vertices, faces = capsule_mesh(sx, sy)
        return scene.add_mesh_simple(name, vertices, faces, color=color, **common)
    return scene.add_mesh_simple(name, geom.vertices, geom.faces, color=color, **common)


class KitchenScene:
    """The drawn bodies of one model in one viser server."""

    def __init__(self, server: Any, shapes: list[BodyShapes], poses: Poses) -> None:
        self.server = server
        self.shapes = shapes
        self.frames: list[Any] = []
        self.geoms: list[list[tuple[Any, tuple[int, int, int]]]] = []
        self._index = {shape.name: i for i, shape in enumerate(shapes)}
        self._shown: Poses | None = None
        self._painted: set[int] = set()
        self._targets: list[Any] = []
        scene = server.scene
        scene.set_up_direction("+z")
        scene.add_grid(f"{ROOT}_floor", width=4.0, height=4.0, plane="xy", cell_size=0.1, section_size=0.5)
        for index, shape in enumerate(shapes):
            position, wxyz = poses.positions[index], poses.quats[index]
            frame = scene.add_frame(f"{ROOT}/{shape.name}", show_axes=False, position=position, wxyz=wxyz,
                                    visible=bool(position[2] > PARKED_BELOW))
            self.frames.append(frame)
            self.geoms.append([(_add_geom(scene, f"{ROOT}/{shape.name}/{k}", geom), geom.rgb255())
                               for k, geom in enumerate(shape.geoms)])
        self._shown = Poses(poses.positions.copy(), poses.quats.copy())

    def show(self, poses: Poses) -> None:
        """Move every body that moved to its pose in `poses` (one batch of messages)."""
        shown = self._shown
        with self.server.atomic():
            for index, frame in enumerate(self.frames):
                position, wxyz = poses.positions[index], poses.quats[index]
                if shown is not None and np.array_equal(shown.positions[index], position) \
                        and np.array_equal(shown.quats[index], wxyz):
                    continue
                frame.position = position
                frame.wxyz = wxyz
                frame.visible = bool(position[2] > PARKED_BELOW)
        self._shown = Poses(poses.positions.copy(), poses.quats.copy())

    def highlight(self, bodies: Iterable[str]) -> list[str]:
        """Paint these bodies red (and every other body its own colour); returns the names found."""
        wanted = {self._index[name] for name in bodies if name in self._index}
        with self.server.atomic():
            for index in self._painted - wanted:
                for handle, rgb in self.geoms[index]:
                    handle.color = rgb
            for index in wanted - self._painted:
                for handle, _ in self.geoms[index]:
                    handle.color = HIGHLIGHT_RGB
        self._painted = wanted
        return [self.shapes[i].name for i in sorted(wanted)]

    def show_targets(self, targets: Iterable[np.ndarray]) -> int:
        """Axes at these 4 x 4 TCP poses (a failure's targets with no IK), replacing earlier ones."""
        for handle in self._targets:
            handle.remove()
        self._targets = []
        for index, T in enumerate(targets):
            position, wxyz = to_xyz_quat(np.asarray(T, dtype=float))
            self._targets.append(self.server.scene.add_frame(
                f"/failure_target_{index}", axes_length=0.08, axes_radius=0.004, position=position, wxyz=wxyz))
        return len(self._targets)
