"""`--poses perceived` with a model: the planning scene stands the objects where the model's own
object estimator saw them. A box the model puts on the plate makes the apple "perceived on the
plate", and the motion level's feedback says so; the right box plans. The model is the real
client against a chat-completions server on 127.0.0.1."""

from __future__ import annotations

import json

import pytest

from tests.support.openai_server import FakeOpenAIServer
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.pipeline.methods import MethodSettings, run_with

INIT = "(:init (HandEmpty a_bot) (HandEmpty b_bot) (At apple tray) (isNotFree tray))"
GOAL = "(:goal (and (At apple plate)))"


@pytest.fixture(scope="module")
def problem():
    p = load_problem("pick_and_place", 1)
    boxes = dict((label, box) for label, box in json.loads(p.boxes_path.read_text()))
    spec = p.episode_spec()
    return spec, boxes


def _episode(spec, apple_box, tmp_path):
    detected = json.dumps({"objects": [{"label": "apple", "box": apple_box},
                                       {"label": "plate", "box": [0.31, 0.775, 0.43, 0.936]}]})
    with FakeOpenAIServer() as server:
        server.push(detected, INIT, GOAL)
        settings = MethodSettings(interpreter="vilain", model_flags={"base_url": server.base_url, "model": "fake-vlm"},
                                  cache_dir=str(tmp_path / "cache"), poses="perceived")
        return run_with(settings, spec, max_cp=0, seed=0)


def test_the_models_box_on_the_plate_is_where_the_planner_thinks_the_apple_is(problem, tmp_path):
    spec, boxes = problem
    plate = boxes["plate"]
    width, height = boxes["apple"][2] - boxes["apple"][0], boxes["apple"][3] - boxes["apple"][1]
    cx, cy = (plate[0] + plate[2]) / 2, (plate[1] + plate[3]) / 2
    wrong = [round(cx - width / 2, 4), round(cy - height / 2, 4), round(cx + width / 2, 4), round(cy + height / 2, 4)]
    record = _episode(spec, wrong, tmp_path)
    assert not record.success
    (attempt,) = record.attempts
    assert attempt.feedback.source == "motion"
    assert "the apple was perceived at (" in attempt.feedback.message and "on plate" in attempt.feedback.message
    perceived = {p.name: p for p in attempt.stats.perceived_poses}
    assert perceived["apple"].support == "plate"  # the scene's own boxes would have put it on the tray


def test_the_models_right_box_plans(problem, tmp_path):
    spec, boxes = problem
    record = _episode(spec, boxes["apple"], tmp_path)
    assert record.success, record.attempts[-1].feedback and record.attempts[-1].feedback.message
    assert record.plan == ["(pick a_bot apple tray)", "(place a_bot apple plate)"]
