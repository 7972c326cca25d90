"""The world as last observed, written as a scene: items where the state has them, on what it has
them on; a world a scene file cannot describe (an object in a hand, one gone) is refused by name."""

from __future__ import annotations

import numpy as np
import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.perception.observed_scene import NoSceneForm, observed_scene
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.state import initial_state


@pytest.fixture(scope="module")
def start():
    scene = load_problem("pick_and_place", 1).scene()
    model = build_model(scene)
    return scene, initial_state(model, scene)


def test_an_item_moved_stands_in_the_scene_where_it_was_observed(start):
    scene, state = start
    pose = np.array(state.object_pose("apple"))
    pose[:2, 3] += (0.01, -0.02)
    world = observed_scene(scene, state.with_object_pose("apple", pose, on=scene.item("apple").on))
    x, y, _ = world.item("apple").pose.xyz
    assert (x, y) == pytest.approx((float(pose[0, 3]), float(pose[1, 3])), abs=1e-5)
    assert world.item("apple").on == scene.item("apple").on


def test_a_world_with_something_in_a_hand_or_gone_has_no_scene_form(start):
    scene, state = start
    with pytest.raises(NoSceneForm, match="in a_bot's hand"):
        observed_scene(scene, state.attach("apple", "a_bot"))
    with pytest.raises(NoSceneForm, match="the apple is no longer in the world"):
        observed_scene(scene, state.remove_object("apple"))
