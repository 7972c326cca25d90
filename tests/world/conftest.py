"""Shared fixtures of the world tests: models are compiled once per session (a few ms each)."""

from __future__ import annotations

import pytest

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.world.collision import CollisionChecker
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.examples import resolve_scene
from vilain_tamp.world.state import initial_state


@pytest.fixture(scope="session")
def apple_model():
    return build_model(resolve_scene("pick_place_apple"))


@pytest.fixture(scope="session")
def cucumber_model():
    return build_model(resolve_scene("slice_serve_cucumber"))


@pytest.fixture(scope="session")
def apple_checker(apple_model):
    return CollisionChecker(apple_model)


@pytest.fixture(scope="session")
def cucumber_checker(cucumber_model):
    return CollisionChecker(cucumber_model)


@pytest.fixture()
def apple_state(apple_model):
    return initial_state(apple_model)


@pytest.fixture()
def cucumber_state(cucumber_model):
    return initial_state(cucumber_model)
