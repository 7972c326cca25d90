"""What physics needs of the movable objects: density per material, friction, the time step.

The execution model (execution/physics_model.py) and the placement judgement (world/settle.py)
both read these, so that a placement judged stable is judged in the physics it is executed in.
"""

from __future__ import annotations

import mujoco

__all__ = ["DENSITY", "FRICTION", "TIMESTEP", "make_physical"]

#: densities (kg/m^3) by what a geom is: foods ~ water, a knife's handle plastic, its blade steel
DENSITY = {"food": 950.0, "slices": 950.0, "tool": 1100.0, "blade": 7800.0}
FRICTION = (1.0, 0.005, 0.0001)  # sliding, torsional, rolling
TIMESTEP = 0.002


def make_physical(body: mujoco.MjsBody, kind: str) -> None:
    """Give the collision geoms of a movable object's body its material's density and friction
    (a tool's thin parts, its blade, are steel)."""
    for index, geom in enumerate(body.geoms):
        if not geom.contype:
            continue
        blade = kind == "tool" and index > 0 and min(geom.size[:3][geom.size[:3] > 0]) < 0.003
        geom.density = DENSITY["blade" if blade else kind]
        geom.friction = list(FRICTION)
        geom.condim = 4
