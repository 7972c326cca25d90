"""An imported problem's photo is what the model sees: its bytes reach the (local, 127.0.0.1) model
server unchanged, the record says so, and a Qwen-format answer on it yields the right objects.
`--observation render` shows the rendered scene instead; a problem without a photo cannot be asked
for one. The dataset is the test fixture in the authors' layout (tests/fixtures/vilain_dataset)."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from tests.support.openai_server import FakeOpenAIServer
from tests.test_public_api import _episode_validator
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.curation.importer.importer import import_dataset
from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.vilain.answers.boxes import qwen_input_size
from vilain_tamp.pipeline.methods import MethodSettings, run_with
from vilain_tamp.pipeline.model_usage import Prompting

FIXTURE = Path(__file__).resolve().parent.parent / "fixtures" / "vilain_dataset" / "moving"
INIT = "(:init (HandEmpty a_bot) (HandEmpty b_bot) (At apple tray) (isNotFree tray) (ToolHolder knife_holder) " \
       "(isWorkspace cutting_board))"
GOAL = "(:goal (and (At apple plate)))"


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    out = tmp_path_factory.mktemp("imported")
    import_dataset(FIXTURE, out, render=False)
    return load_problem("pick_and_place", 1, out)


def _qwen_answer(photo_size: tuple[int, int], boxes: dict[str, list[float]]) -> str:
    """Qwen2.5-VL's native answer: bbox_2d in pixels of the input its processor makes of the photo."""
    width, height = qwen_input_size(*photo_size)
    entries = [{"bbox_2d": [round(b[0] * width), round(b[1] * height), round(b[2] * width), round(b[3] * height)],
                "label": label} for label, b in boxes.items()]
    return "```json\n" + json.dumps(entries) + "\n```"


def _run(spec, tmp_path, *answers, **settings):
    with FakeOpenAIServer() as server:
        server.push(*answers)
        chosen = MethodSettings(interpreter="vilain", model_flags={"base_url": server.base_url, "model": "fake-vlm"},
                                cache_dir=str(tmp_path / "cache"), **settings)
        record = run_with(chosen, spec, max_cp=0, seed=0)
        return record, server.chat_requests


def test_the_photo_is_sent_and_a_qwen_answer_on_it_names_the_objects(imported, tmp_path):
    photo = imported.observation_path.read_bytes()
    assert imported.observation_size == (1280, 720)
    theirs = {"plate": [0.30985, 0.77506, 0.43003, 0.93619], "apple": [0.44321, 0.60819, 0.47948, 0.67298]}
    record, requests = _run(imported.episode_spec(), tmp_path, _qwen_answer((1280, 720), theirs), INIT, GOAL,
                            box_format="qwen")
    detector, init, goal = requests
    assert detector.images() == [photo] and init.images() == [photo]  # the photo's own bytes, not a render
    assert detector.response_format is None  # a schema would forbid Qwen's native answer
    assert "bbox_2d" in "\n".join(detector.texts())
    assert record.observation is not None
    assert record.observation.to_dict() == {"source": "photo", "file": str(imported.observation_path),
                                            "sha256": hashlib.sha256(photo).hexdigest(), "bytes": len(photo),
                                            "size": [1280, 720], "original_size": [1280, 720], "resized": None}
    first = record.attempts[0]
    problem = first.problem_text
    assert "apple - food" in problem and "plate - location" in problem, problem
    assert "plate2" not in problem
    calls = {call["purpose"]: call for call in first.model_calls}
    assert calls["object_estimator"]["answer_format"] == "qwen"
    assert record.model_usage.prompting == Prompting("project", "qwen")
    # the init prompt shows the boxes, normalised again: the apple's pixels of the 1288 x 728 input
    assert "- apple: [0.443, 0.609, 0.480, 0.673]" in "\n".join(init.texts())
    _assert_valid(record)


def _assert_valid(record) -> None:
    """The record, its observation and answer formats included, validates against the shipped schema."""
    _, validator = _episode_validator()
    errors = [f"{error.json_path}: {error.message}" for error in validator.iter_errors(record.to_dict())]
    assert not errors, errors
    written = record.to_dict()
    broken = {**written, "observation": {**written["observation"], "source": "camera"}}
    assert any("observation" in error.json_path for error in validator.iter_errors(broken))


def test_render_shows_the_scene_instead_and_a_problem_without_a_photo_has_none(imported, tmp_path):
    # the detector's answers are unusable, so the episode ends at the problem's validation: only the image
    # matters; through the API, which renders the scene itself and says so
    from vilain_tamp.api import run_episode

    with FakeOpenAIServer() as server:
        server.push("no", "no", "no")
        settings = MethodSettings(interpreter="vilain", model_flags={"base_url": server.base_url, "model": "fake-vlm"},
                                  cache_dir=None, observation="render")
        record = run_episode(imported, settings=settings, max_cp=0, out=tmp_path / "episode")
        requests = server.chat_requests
    assert (tmp_path / "episode" / "observation.png").read_bytes() == requests[0].images()[0]
    assert requests[0].images() and requests[0].images() != [imported.observation_path.read_bytes()]
    assert record.observation is not None and record.observation.kind == "render" and record.observation.file is None
    _assert_valid(record)
    packaged = load_problem("pick_and_place", 1)
    with pytest.raises(InputError, match="no photo"):
        run_with(MethodSettings(interpreter="vilain", observation="photo", model_flags={"base_url": "http://127.0.0.1:9",
                                                                                        "model": "fake-vlm"}),
                 packaged.episode_spec(), max_cp=0, seed=0)


def test_perceived_poses_place_the_photos_boxes_by_the_camera_fitted_to_it(imported, tmp_path):
    assert imported.observation_camera is not None  # the importer kept the camera it fitted to the photo
    spec = imported.episode_spec()
    tray_apple = [0.44321, 0.60819, 0.47948, 0.67298]  # where the authors' photo shows it
    plate = [0.30985, 0.77506, 0.43003, 0.93619]
    cx, cy = (plate[0] + plate[2]) / 2, (plate[1] + plate[3]) / 2
    w, h = (tray_apple[2] - tray_apple[0]) / 2, (tray_apple[3] - tray_apple[1]) / 2
    on_plate = [cx - w, cy - h - 0.02, cx + w, cy + h - 0.02]
    supports = {}
    for name, apple in (("tray", tray_apple), ("plate", on_plate)):
        answer = _qwen_answer((1280, 720), {"plate": plate, "apple": apple})
        record, _ = _run(spec, tmp_path / name, answer, INIT, GOAL, box_format="qwen", poses="perceived")
        perceived = {p.name: p for p in record.attempts[0].stats.perceived_poses}
        supports[name] = perceived["apple"]
    assert supports["tray"].support == "tray" and supports["tray"].error_m < 0.03
    assert supports["plate"].support == "plate"
    assert "as the camera fitted to the photo sees its box" in supports["plate"].note
