"""Camera observations: images, depth, segmentation and boxes that enclose each object."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from vilain_tamp.world import gl
from vilain_tamp.world.camera import DEFAULT_SIZE, Camera, RenderingUnavailable, render, save_boxes, save_png
from vilain_tamp.world.model import CAMERA_EYE, CAMERA_FOVY, CAMERA_TARGET, build_model
from vilain_tamp.world.pose import inverse, look_at
from vilain_tamp.world.scene import list_example_scenes, resolve_scene
from vilain_tamp.world.state import initial_state

SIZE = (480, 270)


@pytest.fixture(scope="module")
def gl_context():
    try:
        return gl.create_context()
    except RenderingUnavailable as error:
        pytest.skip(f"no offscreen OpenGL library could be loaded: {error}")


@pytest.fixture(scope="module")
def observations(gl_context):
    out = {}
    for name in list_example_scenes():
        model = build_model(resolve_scene(name))
        out[name] = (model, render(model, initial_state(model), size=SIZE))
    return out


def _project(point, size=SIZE):
    """Pixel (u, v) and depth of a world point in the front camera (pinhole, fovy from the model)."""
    camera = inverse(look_at(CAMERA_EYE, CAMERA_TARGET))
    x, y, z = (camera @ np.array([*point, 1.0]))[:3]
    width, height = size
    f = (height / 2) / math.tan(math.radians(CAMERA_FOVY) / 2)
    return width / 2 + f * x / -z, height / 2 - f * y / -z, -z


def test_every_object_has_a_box_that_encloses_its_centre(observations):
    for name, (model, obs) in observations.items():
        scene = model.scene
        labels = [label for label, _ in obs.boxes]
        expected = list(scene.robot_names) + [f.name for f in scene.fixtures] + list(scene.location_names) + list(scene.item_names)
        assert labels == expected, name
        width, height = obs.size
        for label, (x0, y0, x1, y1) in obs.boxes:
            assert 0.0 <= x0 < x1 <= 1.0 and 0.0 <= y0 < y1 <= 1.0, (name, label)
        centres = {item.name: item.pose.xyz for item in scene.items}
        centres.update({loc.name: (loc.centre[0], loc.centre[1], loc.base_z + loc.size[2] / 2) for loc in scene.locations})
        for robot in scene.robots:
            centres[robot.name] = model.kinematics(robot.name).fk(model.home(robot.name))[:3, 3]
        for label, point in centres.items():
            u, v, _ = _project(point)
            x0, y0, x1, y1 = obs.box(label)
            assert x0 * width - 2 <= u <= x1 * width + 2 and y0 * height - 2 <= v <= y1 * height + 2, (name, label, u, v)


def test_segmentation_and_depth_agree_with_geometry(observations):
    model, obs = observations["slice_serve_cucumber"]
    assert obs.segmentation.shape == (SIZE[1], SIZE[0]) and obs.depth.shape == (SIZE[1], SIZE[0])
    assert obs.rgb.shape == (SIZE[1], SIZE[0], 3) and obs.rgb.dtype == np.uint8
    offsets = {"tray": (0.08, 0.12), "bowl": (0.0, 0.0), "plate": (0.0, 0.0), "cutting_board": (0.0, 0.0)}
    for name in ("cucumber", *offsets):
        if name == "cucumber":
            point = model.scene.item(name).pose.xyz
        else:
            loc = model.scene.location(name)
            dx, dy = offsets[name]  # a point of the surface not hidden by an item
            point = (loc.centre[0] + dx, loc.centre[1] + dy, loc.surface_z)
        u, v, z = _project(point)
        label = obs.segmentation[int(v), int(u)]
        assert obs.labels[label] == name
        assert abs(float(obs.depth[int(v), int(u)]) - z) < 0.05, name
    # the two arms are apart: a_bot on the left of the image, b_bot on the right
    assert obs.box("a_bot")[2] < obs.box("b_bot")[0] + 0.05


def test_annotation_sizes_and_files(gl_context, tmp_path, cucumber_model, cucumber_state):
    plain = render(cucumber_model, cucumber_state, size=(320, 180))
    drawn = render(cucumber_model, cucumber_state, size=(320, 180), annotate=True)
    assert plain.rgb.shape == drawn.rgb.shape == (180, 320, 3)
    assert drawn.annotated and not plain.annotated
    assert np.mean(np.any(plain.rgb != drawn.rgb, axis=2)) > 0.005
    assert plain.boxes == drawn.boxes
    save_png(drawn.rgb, tmp_path / "obs.png")
    assert (tmp_path / "obs.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    save_boxes(plain.boxes, tmp_path / "boxes.json")
    assert json.loads((tmp_path / "boxes.json").read_text()) == plain.boxes_json()
    assert DEFAULT_SIZE == (1280, 720)
    with pytest.raises(ValueError):
        Camera(cucumber_model, (4, 4))


def test_state_changes_show_in_the_image(gl_context, apple_model, apple_state):
    hidden = apple_state.remove_object("apple")
    obs = render(apple_model, hidden, size=SIZE)
    assert obs.box("apple") is None and obs.box("tray") is not None


def test_missing_gl_names_the_packages(monkeypatch):
    monkeypatch.setattr(gl, "_HOLDER", None)

    def fail(backend, width, height):
        raise ImportError(f"cannot load {backend}")

    monkeypatch.setattr(gl, "_load", fail)
    with pytest.raises(RenderingUnavailable) as info:
        gl.create_context()
    message = str(info.value)
    assert "libegl1 libgl1-mesa-dri" in message and "libosmesa6" in message
    assert "egl: ImportError" in message and "osmesa: ImportError" in message


def test_cached_renderers_go_with_their_model(gl_context):
    """The per-model caches of renderers (world/camera.py, pages/render.py) hold their model
    weakly: once a model is dropped its renderers, GL buffers and scenes go too (a long run of
    perceived episodes builds a model per episode)."""
    import gc
    import weakref

    from vilain_tamp.pages.render import _RENDERERS, renderer_for
    from vilain_tamp.world import camera as camera_module

    model = build_model(resolve_scene("pick_place_apple"))
    state = initial_state(model)
    render(model, state, size=SIZE)
    renderer_for(model, SIZE).pose_data(state)
    cameras = list(camera_module._CAMERAS[model].values())
    gone = weakref.ref(model), weakref.ref(cameras[0]), weakref.ref(_RENDERERS[model][(SIZE[0], SIZE[1], False)])
    del model, state, cameras
    gc.collect()
    assert all(ref() is None for ref in gone)
