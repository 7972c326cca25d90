"""Fixtures the motion tests share: the apple kitchen as a motion world and its start state."""

from __future__ import annotations

import pytest

from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.examples import resolve_scene
from vilain_tamp.world.state import initial_state


@pytest.fixture(scope="module")
def world():
    """pick_place_apple compiled once per test module (a module may override it with its own)."""
    return MotionWorld(build_model(resolve_scene("pick_place_apple")))


@pytest.fixture()
def start(world):
    return initial_state(world.model)
