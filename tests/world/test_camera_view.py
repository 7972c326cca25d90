"""Where things appear in the image, without MuJoCo: camera_view.py agrees with the rendered camera."""

from __future__ import annotations

import numpy as np
import pytest

from vilain_tamp.perception.camera_geometry import CameraGeometry
from vilain_tamp.world.camera_view import image_place, image_places
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.examples import list_example_scenes, resolve_scene


@pytest.mark.parametrize("point", [(0.42, -0.22, 0.77), (0.42, 0.22, 0.77), (0.44, 0.0, 0.8), (-0.3, 0.35, 0.8),
                                   (0.0, -0.527, 0.75), (0.1, 0.3, 1.0)])
def test_image_places_agree_with_the_camera_of_the_model(point) -> None:
    model = build_model(resolve_scene(list_example_scenes()[0]))
    x, y = CameraGeometry.of(model, (1280, 720)).pixel(np.array(point))
    seen = image_place(point)
    assert seen.x == pytest.approx(x, abs=1e-9) and seen.y == pytest.approx(y, abs=1e-9)


def test_a_bot_is_on_the_left_and_b_bot_on_the_right() -> None:
    seen = image_places({"a_bot": (0.0, -0.527), "b_bot": (0.0, 0.525), "plate": (0.42, -0.22), "plate2": (0.42, 0.22)})
    assert seen["a_bot"].x < 0.5 < seen["b_bot"].x and seen["plate"].x < 0.5 < seen["plate2"].x
    assert seen["plate"].depth < seen["a_bot"].depth  # the plates are nearer the camera than the arms' bases


def test_a_point_behind_the_camera_is_refused() -> None:
    with pytest.raises(ValueError, match="behind the camera"):
        image_place((3.0, 0.0, 1.6))
