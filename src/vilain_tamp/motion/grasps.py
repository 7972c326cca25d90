"""Grasp and place candidates from an item's shape: pure geometry, no collision checking.

Conventions (world/robots.py): the TCP lies between the finger pads, its z axis is the
approach direction and the fingers close along its y axis. Candidates come best first:
straight down before tilted, the item's middle before its ends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from vilain_tamp.world.pose import from_rotation, rot_z, translation
from vilain_tamp.world.robots import FINGER_DEPTH, GRIPPER_OPEN
from vilain_tamp.world.scene.types import Item, Location

#: Clearance kept between the fingertips and the surface an item stands on (m).
FINGERTIP_CLEARANCE = 0.012
#: Distance from the TCP down to the fingertips along the approach axis (world/robots.py).
TCP_TO_TIP = 0.015
#: Tilts of the approach about the item's long axis, tried after straight down (rad).
TILTS = (0.0, math.radians(20.0), -math.radians(20.0))
_WIDTH_MARGIN = 0.008


@dataclass(frozen=True)
class GraspCandidate:
    """A TCP pose that would hold the item, with the grasp width and a label for feedback."""

    tcp: np.ndarray  # world pose of the TCP
    width: float  # extent across the fingers
    label: str
    cost: float


def _down_frame(closing_dir: np.ndarray) -> np.ndarray:
    """Rotation with z pointing down and y along the (horizontal) closing direction."""
    y = np.array([closing_dir[0], closing_dir[1], 0.0])
    y /= np.linalg.norm(y)
    z = np.array([0.0, 0.0, -1.0])
    x = np.cross(y, z)
    return np.column_stack([x, y, z])


def _horizontal_axes(item: Item) -> list[tuple[np.ndarray, float, float]]:
    """(long axis direction, length along it, width across it) for the item's two horizontal axes."""
    c, s = math.cos(item.pose.yaw), math.sin(item.pose.yaw)
    ax, ay = np.array([c, s, 0.0]), np.array([-s, c, 0.0])
    sx, sy = item.size[0], item.size[1]
    pairs = [(ax, sx, sy), (ay, sy, sx)]
    pairs.sort(key=lambda p: -p[1])  # the longer horizontal extent is the long axis
    return pairs


def is_elongated(item: Item) -> bool:
    """Longer than 1.4 times its width across: grasped across its length, sliced along it."""
    sx, sy = item.size[0], item.size[1]
    return max(sx, sy) > 1.4 * min(sx, sy)


#: Clearance of the fingertips above the support for a food's slices (8 mm thin): the pads scoop
#: them from just above the board, or they would close above the slices (m).
SCOOP_CLEARANCE = 0.002
#: Least overlap of the fingertips with the item's height for a grasp to hold it (m).
MIN_PAD_OVERLAP = 0.003


def grasp_height(item: Item, surface_z: float, clearance: float = FINGERTIP_CLEARANCE) -> float:
    """TCP height for a top grasp: the item's centre, but never so low the tips touch down.

    The floor is the surface the item stands on; an item that hangs below its support's top (a
    knife's handle beside its holder, the blade in the slot) is held at its middle with the tips
    no lower than its bottom, since the holder's top is not under the handle.
    """
    zmin, zmax = item.z_range()
    centre = 0.5 * (zmin + zmax)
    if zmin < surface_z - 0.002:
        return max(centre, zmin + TCP_TO_TIP)
    return max(centre, surface_z + TCP_TO_TIP + clearance)


def pads_reach(item: Item, tcp_z: float) -> bool:
    """True when straight-down fingertips at `tcp_z` reach at least MIN_PAD_OVERLAP into the
    item's height (closing above an item holds nothing)."""
    _, zmax = item.z_range()
    return tcp_z - TCP_TO_TIP <= zmax - MIN_PAD_OVERLAP


def top_grasps(
    item: Item,
    centre: np.ndarray,
    surface_z: float,
    *,
    offsets: tuple[float, ...] = (0.0, 0.25, -0.25),
    chords: tuple[float, ...] = (0.0,),
    yaw_steps: int = 4,
    clearance: float = FINGERTIP_CLEARANCE,
) -> Iterator[GraspCandidate]:
    """Top-down (and slightly tilted) grasps of the item's main shape standing at `centre`.

    Elongated items are grasped across their width at a few positions along their length
    (`offsets` as fractions of the length); round ones from `yaw_steps` directions, across the
    middle or (`chords`, fractions of the width) on a chord off it, as a fixture hold does.
    `GraspCandidate.width` is how far the fingers must close. An item too flat for the fingertips
    to reach into it above `surface_z` (with `clearance`) has no top grasp.
    """
    z = grasp_height(item, surface_z, clearance)
    if not pads_reach(item, z):
        return
    pairs = _horizontal_axes(item)
    long_dir, length, width = pairs[0]
    elongated = is_elongated(item)
    cands: list[GraspCandidate] = []
    if elongated and width <= GRIPPER_OPEN - _WIDTH_MARGIN:
        for i, off in enumerate(offsets):
            point = np.array([centre[0], centre[1], z]) + long_dir * (off * length)
            closing = np.array([-long_dir[1], long_dir[0], 0.0])
            for flip in (0.0, math.pi):
                for j, tilt in enumerate(TILTS):
                    R = _down_frame(closing) @ rot_z(flip)[:3, :3]
                    R = _tilt_about(R, long_dir, tilt)
                    cost = i * 1.0 + j * 0.5 + (0.1 if flip else 0.0)
                    cands.append(GraspCandidate(from_rotation(R, point), width, f"across at {off:+.2f} length, tilt {math.degrees(tilt):.0f} deg", cost))
    else:
        # A round (or short) item: across its middle (offset 0) from `yaw_steps` directions, or --
        # for the non-zero `offsets`, in their order -- off-centre: the fingers close on a chord at `offset` x diameter
        # from the middle, the TCP's depth axis pointing to the middle. Holding a round food
        # down that way keeps its other half clear for the knife (see `slice_source`).
        across = min(item.size[0], item.size[1])
        radius = across / 2
        for i, off in enumerate(dict.fromkeys(abs(o) for o in chords)):
            shift = off * across
            # the pads (FINGER_DEPTH deep) first meet the item at their edge nearest the middle
            inner = max(0.0, shift - FINGER_DEPTH / 2)
            chord = 2 * math.sqrt(max(radius ** 2 - inner ** 2, 0.0))
            if chord > GRIPPER_OPEN - _WIDTH_MARGIN or chord < 0.01:
                continue
            steps = yaw_steps if off == 0.0 else 2 * yaw_steps
            for k in range(steps):
                yaw = item.pose.yaw + k * (math.pi if off == 0.0 else 2 * math.pi) / steps
                closing = np.array([math.cos(yaw), math.sin(yaw), 0.0])
                side = np.array([-closing[1], closing[0], 0.0])  # towards the grasp from the middle
                point = np.array([centre[0], centre[1], z]) + side * shift
                for flip in (0.0, math.pi):
                    for j, tilt in enumerate(TILTS):
                        R = _down_frame(closing) @ rot_z(flip)[:3, :3]
                        R = _tilt_about(R, side, tilt)
                        cost = i * 1.0 + k * 0.3 + j * 0.5 + (0.1 if flip else 0.0)
                        where = "across the middle" if off == 0.0 else f"{100 * off:.0f}% of its width off the middle"
                        cands.append(GraspCandidate(from_rotation(R, point), chord,
                                                    f"{where}, from {math.degrees(yaw) % 360:.0f} deg, tilt {math.degrees(tilt):.0f} deg", cost))
    cands.sort(key=lambda c: c.cost)
    yield from cands


def _tilt_about(R: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    if angle == 0.0:
        return R
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rot = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)
    tilted: np.ndarray = rot @ R
    return tilted


def place_positions(location: Location, item: Item, rings: int = 2) -> Iterator[tuple[float, float]]:
    """Candidate (x, y) for the item's centre inside the location, centre first, then rings."""
    cx, cy = location.centre
    yield (cx, cy)
    xmin, ymin, xmax, ymax = item.footprint()
    half = 0.5 * max(xmax - xmin, ymax - ymin)
    for ring in range(1, rings + 1):
        radius = ring * 0.05
        for k in range(8):
            a = k * math.pi / 4 + ring * math.pi / 8
            x, y = cx + radius * math.cos(a), cy + radius * math.sin(a)
            if location.contains_xy(x, y, margin=min(half, 0.5 * min(location.size[0], location.size[1]) - 1e-3)):
                yield (x, y)


def approach_offset(tcp: np.ndarray, distance: float) -> np.ndarray:
    """The TCP pose `distance` back along its approach axis (the pre-grasp)."""
    backed_off: np.ndarray = tcp @ translation((0.0, 0.0, -distance))
    return backed_off
