"""What perception reads of a physics simulation: the two protocols execution's classes meet.

Perception sits below execution, so it cannot know the physics model (execution/physics_model.py)
or the simulator (execution/simulator.py) by name. It needs little of them: of the model, the
compiled MuJoCo model wrapped like the planning kitchen and each movable object's collision geoms
(to fit shapes to camera points); of a running simulation, its MjData (to render), the time, which
objects are in the world and where, the arms' joints and TCPs, and what touches what (to build
the belief). These protocols say exactly that, and `PhysicsModel` and `Simulator` meet them.
"""

from __future__ import annotations

from typing import Mapping, Protocol, Sequence

import mujoco
import numpy as np

from vilain_tamp.world.model.kitchen import KitchenModel

__all__ = ["PhysicsScene", "Sensors"]


class PhysicsScene(Protocol):
    """A compiled physics model of one kitchen, with the lookups perception needs."""

    @property
    def kitchen(self) -> KitchenModel:
        """The physics MjModel wrapped like the planning model (labels, objects, camera)."""
        ...

    @property
    def mj(self) -> mujoco.MjModel: ...

    @property
    def object_geoms(self) -> Mapping[str, np.ndarray]:
        """Movable object -> its collision geoms."""
        ...


class Sensors(Protocol):
    """A running simulation as the executor senses it (and, for the record, its truth)."""

    @property
    def kitchen(self) -> KitchenModel: ...

    @property
    def robots(self) -> Sequence[str]: ...

    @property
    def d(self) -> mujoco.MjData:
        """The simulation's current MjData (what the camera renders)."""
        ...

    @property
    def time(self) -> float: ...

    def present(self) -> set[str]:
        """The objects in the world (not parked)."""
        ...

    def object_pose(self, name: str) -> np.ndarray: ...

    def joints(self, robot: str) -> np.ndarray: ...

    def tcp_pose(self, robot: str) -> np.ndarray: ...

    def finger_contacts(self, robot: str, name: str) -> tuple[bool, bool]:
        """(left, right): does each finger of `robot` touch object `name` now?"""
        ...

    def touching(self, name: str) -> set[int]:
        """Geom ids in contact with object `name`."""
        ...
