"""`vilain-tamp render` on shipped and malformed scenes."""

from __future__ import annotations

import json

import pytest

from vilain_tamp.cli import main
from vilain_tamp.world import gl
from vilain_tamp.world.camera import RenderingUnavailable


@pytest.fixture(scope="module")
def gl_context():
    try:
        return gl.create_context()
    except RenderingUnavailable as error:
        pytest.skip(f"no offscreen OpenGL library could be loaded: {error}")


def test_render_example_scene(gl_context, tmp_path, capsys):
    out, boxes = tmp_path / "obs.png", tmp_path / "boxes.json"
    code = main(["render", "slice_serve_cucumber", "--out", str(out), "--boxes", str(boxes), "--annotate", "--size", "320x180"])
    assert code == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    listed = json.loads(boxes.read_text())
    labels = [label for label, _ in listed]
    for name in ("a_bot", "b_bot", "table", "tray", "cutting_board", "knife_holder", "bowl", "plate", "cucumber", "knife"):
        assert name in labels
    assert all(len(box) == 4 and all(0.0 <= v <= 1.0 for v in box) for _, box in listed)
    assert "wrote" in capsys.readouterr().out


def test_render_scene_file_path(gl_context, tmp_path):
    from vilain_tamp.world.scene import example_scene_path

    scene = tmp_path / "apple.json"
    scene.write_text(example_scene_path("pick_place_apple").read_text())
    assert main(["render", str(scene), "--out", str(tmp_path / "a.png"), "--size", "160x90"]) == 0


def test_malformed_scene_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"name": "bad", "items": [{"name": "apple", "kind": "food", "shape": "sphere",
                                                         "size": [0.1, -1, 0.1], "pose": {"xyz": [0, 0, 0.8]}, "on": "table"}]}))
    assert main(["render", str(bad), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "items[0].size: expected 3 positive numbers" in err[0] and "Traceback" not in err[0]
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("argv, words", [
    (["render", "no_such_scene", "--out", "x.png"], "no such scene file or example scene"),
    (["render", "pick_place_apple"], "missing --out"),
    (["render", "pick_place_apple", "--out", "/no/such/dir/x.png"], "does not exist"),
])
def test_bad_arguments(argv, words, capsys):
    assert main(argv) == 2
    assert words in capsys.readouterr().err


def test_bad_size_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as info:
        main(["render", "pick_place_apple", "--out", "x.png", "--size", "big"])
    assert info.value.code == 2
    assert "WIDTHxHEIGHT" in capsys.readouterr().err
