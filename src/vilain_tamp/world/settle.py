"""Where released objects come to rest: a tiny MuJoCo model of one location and a few objects.

The placement judgement (motion/placement.py) asks this whether an object let go at a pose stays
on or in its location. Nothing but the location, the table top under it (a plane) and the
objects is modelled: no robots, no other locations, so a check is a few hundred steps of a
model with a handful of geoms (benchmarks/placement_physics.py measures it). The objects are
free bodies with the materials of the execution model (world/materials.py); the objects already
standing there may be pushed, and are judged too. Compiled models are cached per location and
object shapes, verdicts per pose (to 0.5 mm and 0.01 rad), for the life of the process.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import mujoco
import numpy as np

from vilain_tamp.world.materials import TIMESTEP, make_physical
from vilain_tamp.world.model.items import add_item, add_slices
from vilain_tamp.world.model.locations import add_location
from vilain_tamp.world.model.names import slices_name, wall_name
from vilain_tamp.world.pose import quat_from_matrix
from vilain_tamp.world.scene.types import Item, Location, Part, Pose

__all__ = ["Body", "Rest", "SETTLE_TIME", "forget_verdicts", "settle", "tilt"]

#: longest simulated time after the release (s); most placements come to rest well before
SETTLE_TIME = 0.6
#: a body is at rest once it moves slower than these (m/s, rad/s) for REST_STEPS steps in a row,
#: judged no earlier than MIN_TIME (s) after the release (an object let go starts at rest, and one
#: that tips over an edge starts turning slowly)
REST_SPEED, REST_SPIN, REST_STEPS, MIN_TIME = 0.01, 0.2, 50, 0.2
#: steps simulated between two looks at the velocities
CHUNK = 25
_GREY = (0.5, 0.5, 0.5, 1.0)


@dataclass(frozen=True)
class Body:
    """One object to simulate: an item (or, with `slices`, the slices of the food `item`) at `pose`."""

    name: str
    item: Item
    pose: np.ndarray  # 4x4, world
    slices: bool = False

    def shape_key(self) -> tuple:
        it = self.item
        parts = tuple((p.shape, p.size, p.offset) for p in it.parts)
        return (self.name, it.name, self.slices, it.kind, it.shape, it.size, parts)

    def label(self) -> str:
        """How the problem names it: the food's name, with 'slices' for its slices."""
        return f"{self.item.name} slices" if self.slices else self.item.name

    def pose_key(self) -> tuple:
        T = np.asarray(self.pose, dtype=float)
        return tuple(np.round(T[:3, 3] / 0.0005).astype(int).tolist()) + tuple(np.round(T[:3, :3] / 0.01).astype(int).ravel().tolist())


@dataclass(frozen=True)
class Rest:
    """How a simulated release ended, for each body (in the order given, the released one first).

    `touches[k]` names what body k touches at the end: "support" (the location's surface),
    "wall" (its walls or rim), "ground" (the table under it) and the names of the other bodies;
    `rim_contact[k]` the highest point (z, world) where it touches the walls, if it does."""

    names: tuple[str, ...]
    at_rest: bool
    seconds: float
    poses: tuple[np.ndarray, ...]
    touches: tuple[frozenset[str], ...]
    rim_contact: tuple[float | None, ...]


def settle(location: Location, bodies: Sequence[Body]) -> Rest:
    """Let `bodies` go at their poses on `location` and simulate until they are at rest (or SETTLE_TIME)."""
    shapes = tuple(b.shape_key() for b in bodies)
    poses = tuple(b.pose_key() for b in bodies)
    return _settled(location, shapes, poses, tuple(bodies))


def _settled(location: Location, shapes: tuple, poses: tuple, bodies: tuple[Body, ...]) -> Rest:
    key = (location, shapes, poses)
    hit = _VERDICTS.get(key)
    if hit is None:
        hit = _simulate(location, bodies)
        if len(_VERDICTS) > 20000:
            _VERDICTS.clear()
        _VERDICTS[key] = hit
    return hit


_VERDICTS: dict[tuple, Rest] = {}


def forget_verdicts() -> None:
    """Empty the verdict cache (the compiled models stay): the next release is simulated afresh."""
    _VERDICTS.clear()


@dataclass
class _Compiled:
    model: mujoco.MjModel
    data: mujoco.MjData
    body_ids: tuple[int, ...]
    qpos: tuple[int, ...]
    qvel: tuple[int, ...]
    support: int
    wall: int
    ground: int


@lru_cache(maxsize=256)
def _compiled(location: Location, shapes: tuple) -> _Compiled:
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    ground = spec.worldbody.add_body(name="ground", pos=[location.centre[0], location.centre[1], location.base_z])
    ground.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[2.0, 2.0, 0.1], contype=1, conaffinity=1)
    add_location(spec, location)
    for name, food, slices, kind, shape, size, parts in shapes:
        item = Item(food, kind, shape, size, _GREY, Pose((0.0, 0.0, 0.0), 0.0), location.name,
                    tuple(Part(p_shape, p_size, p_offset, _GREY) for p_shape, p_size, p_offset in parts))
        if slices:
            add_slices(spec, item, np.eye(4))
        else:
            add_item(spec, item)
        body = spec.body(slices_name(food) if slices else food)
        body.name = name
        make_physical(body, "slices" if slices else kind)
    model = spec.compile()
    names = [s[0] for s in shapes]
    ids = tuple(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, n) for n in names)
    walls = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, wall_name(location.name))
    return _Compiled(model, mujoco.MjData(model), ids,
                     tuple(int(model.jnt_qposadr[model.body_jntadr[b]]) for b in ids),
                     tuple(int(model.jnt_dofadr[model.body_jntadr[b]]) for b in ids),
                     mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, location.name), walls,
                     mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "ground"))


def _simulate(location: Location, bodies: Sequence[Body]) -> Rest:
    c = _compiled(location, tuple(b.shape_key() for b in bodies))
    m, d = c.model, c.data
    mujoco.mj_resetData(m, d)
    for body, adr in zip(bodies, c.qpos):
        T = np.asarray(body.pose, dtype=float)
        d.qpos[adr:adr + 3] = T[:3, 3]
        d.qpos[adr + 3:adr + 7] = quat_from_matrix(T[:3, :3])
    still, steps, limit = 0, 0, int(round(SETTLE_TIME / m.opt.timestep))
    while steps < limit:
        mujoco.mj_step(m, d, nstep=CHUNK)
        steps += CHUNK
        slow = all(np.linalg.norm(d.qvel[v:v + 3]) < REST_SPEED and np.linalg.norm(d.qvel[v + 3:v + 6]) < REST_SPIN
                   for v in c.qvel)
        still = still + CHUNK if slow else 0
        if still >= REST_STEPS and steps * m.opt.timestep >= MIN_TIME - 1e-9:
            break
    mujoco.mj_forward(m, d)
    names = {b: body.name for b, body in zip(c.body_ids, bodies)}
    touches: list[set[str]] = [set() for _ in bodies]
    rim: list[float | None] = [None for _ in bodies]
    for k in range(d.ncon):
        contact = d.contact[k]
        if contact.dist > 0.001:
            continue
        a, b = int(m.geom_bodyid[contact.geom[0]]), int(m.geom_bodyid[contact.geom[1]])
        for mine, other in ((a, b), (b, a)):
            if mine not in names:
                continue
            index = c.body_ids.index(mine)
            what = ("support" if other == c.support else "wall" if other == c.wall else
                    "ground" if other == c.ground else names.get(other, "other"))
            touches[index].add(what)
            if what == "wall":
                z = float(contact.pos[2])
                highest = rim[index]
                rim[index] = z if highest is None else max(z, highest)
    poses = []
    for b in c.body_ids:
        T = np.eye(4)
        T[:3, :3] = d.xmat[b].reshape(3, 3)
        T[:3, 3] = d.xpos[b]
        poses.append(T)
    return Rest(names=tuple(b.name for b in bodies), at_rest=still >= REST_STEPS, seconds=steps * m.opt.timestep, poses=tuple(poses),
                touches=tuple(frozenset(t) for t in touches), rim_contact=tuple(rim))


def tilt(before: np.ndarray, after: np.ndarray) -> float:
    """Angle (rad) between a body's up axis before and after."""
    return math.acos(max(-1.0, min(1.0, float(np.dot(before[:3, 2], after[:3, 2])))))
