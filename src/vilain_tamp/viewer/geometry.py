"""The shapes of the MuJoCo model as the viewer draws them: one entry per body, its geoms in its frame.

The viewer sends each geom once, as a child of its body's frame, and afterwards moves only the
body frames; so the scene it shows is exactly the model the planner checked (the same boxes,
cylinders, capsules, spheres and meshes, at the same offsets), not a second description of the
kitchen. Geoms with no extent to draw (the floor plane) are left to the viewer's grid.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = ["BodyShapes", "GeomShape", "body_shapes", "capsule_mesh", "PARKED_BELOW"]

#: bodies under this height are parked out of the world (absent objects, slices not cut yet)
PARKED_BELOW = -1.0

_KINDS = {
    int(mujoco.mjtGeom.mjGEOM_BOX): "box",
    int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
    int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule",
    int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere",
    int(mujoco.mjtGeom.mjGEOM_ELLIPSOID): "ellipsoid",
    int(mujoco.mjtGeom.mjGEOM_MESH): "mesh",
}


@dataclass(frozen=True)
class GeomShape:
    """One geom: its kind, MuJoCo size, pose in its body, colour, and for meshes the triangles."""

    name: str
    kind: str
    size: tuple[float, float, float]
    position: tuple[float, float, float]
    wxyz: tuple[float, float, float, float]
    rgba: tuple[float, float, float, float]
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None

    def rgb255(self) -> tuple[int, int, int]:
        red, green, blue = (int(round(255 * min(1.0, max(0.0, c)))) for c in self.rgba[:3])
        return red, green, blue


@dataclass(frozen=True)
class BodyShapes:
    """A body that has something to draw."""

    body_id: int
    name: str
    geoms: tuple[GeomShape, ...]


def _three(values: np.ndarray) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in values)
    return x, y, z


def _four(values: np.ndarray) -> tuple[float, float, float, float]:
    w, x, y, z = (float(v) for v in values)
    return w, x, y, z


def _mesh(mj: mujoco.MjModel, mesh_id: int) -> tuple[np.ndarray, np.ndarray]:
    start, count = int(mj.mesh_vertadr[mesh_id]), int(mj.mesh_vertnum[mesh_id])
    first, faces = int(mj.mesh_faceadr[mesh_id]), int(mj.mesh_facenum[mesh_id])
    return (np.array(mj.mesh_vert[start:start + count], dtype=np.float32),
            np.array(mj.mesh_face[first:first + faces], dtype=np.uint32))


def body_shapes(mj: mujoco.MjModel) -> list[BodyShapes]:
    """Every body with a drawable geom, in body order, each geom in body order too."""
    by_body: dict[int, list[GeomShape]] = {}
    for g in range(mj.ngeom):
        kind = _KINDS.get(int(mj.geom_type[g]))
        if kind is None or mj.geom_rgba[g][3] <= 0.0:
            continue
        body = int(mj.geom_bodyid[g])
        vertices = faces = None
        if kind == "mesh":
            vertices, faces = _mesh(mj, int(mj.geom_dataid[g]))
        by_body.setdefault(body, []).append(GeomShape(
            name=mj.geom(g).name or f"geom{g}", kind=kind,
            size=_three(mj.geom_size[g]),
            position=_three(mj.geom_pos[g]),
            wxyz=_four(mj.geom_quat[g]),
            rgba=_four(mj.geom_rgba[g]),
            vertices=vertices, faces=faces))
    return [BodyShapes(body, mj.body(body).name or f"body{body}", tuple(geoms))
            for body, geoms in sorted(by_body.items())]


def capsule_mesh(radius: float, half_length: float, rings: int = 6, segments: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """A capsule along z centred at the origin (MuJoCo's convention), as vertices and triangles.

    Viser has no capsule primitive: rings of latitude over the upper hemisphere (lifted by
    `half_length`), then over the lower one (lowered by it); the band between the two equators is
    the cylinder. Triangles wind counter-clockwise seen from outside.
    """
    rings_theta = [(t, half_length) for t in np.linspace(0.0, np.pi / 2, rings + 1)]
    rings_theta += [(t, -half_length) for t in np.linspace(np.pi / 2, np.pi, rings + 1)]
    phis = np.linspace(0.0, 2 * np.pi, segments, endpoint=False)
    vertices = [(radius * np.sin(t) * np.cos(p), radius * np.sin(t) * np.sin(p), radius * np.cos(t) + lift)
                for t, lift in rings_theta for p in phis]
    faces: list[tuple[int, int, int]] = []
    for r in range(len(rings_theta) - 1):
        for s in range(segments):
            a, b = r * segments + s, r * segments + (s + 1) % segments
            faces += [(a, a + segments, b), (b, a + segments, b + segments)]
    return np.array(vertices, dtype=np.float32), np.array(faces, dtype=np.uint32)
