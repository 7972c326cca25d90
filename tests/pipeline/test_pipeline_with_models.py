"""ViLaIn-TAMP with a model, end to end: the real openai client against a chat-completions server on
127.0.0.1 serving scripted answers; a corrective round fixes a motion failure; replay is offline."""

import json

import pytest

from tests.support.openai_server import FakeOpenAIServer
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.pipeline.methods import MethodSettings, run_with

BOXES = json.dumps({"objects": [
    {"label": "cucumber", "box": [0.42, 0.62, 0.52, 0.66]},
    {"label": "plate", "box": [0.23, 0.77, 0.36, 0.93]},
    {"label": "plate", "box": [0.64, 0.77, 0.77, 0.93]},
    {"label": "bowl", "box": [0.45, 0.76, 0.55, 0.9]},
    {"label": "knife", "box": [0.6, 0.47, 0.68, 0.51]},
]})
FACTS = """(HandEmpty a_bot) (HandEmpty b_bot) (At cucumber tray) (isNotFree tray) (At knife knife_holder)
    (isNotFree knife_holder) (ToolHolder knife_holder) (isWorkspace cutting_board)"""
# the model wrongly believes b_bot cannot take the knife: the planner sends a_bot, which cannot reach it
INIT = f"(:init {FACTS} (CanNotReach b_bot knife knife_holder))"
GOAL = "(:goal (and (isSliced cucumber) (Served cucumber bowl)))"
REVISED = f"""(define (problem vilain_problem) (:domain cooking)
  (:objects a_bot b_bot - robot tray cutting_board knife_holder plate plate2 bowl - location
            cucumber - food knife - tool)
  (:init {FACTS} (CanNotReach a_bot knife knife_holder))
  {GOAL})"""


@pytest.fixture
def spec():
    p = load_problem("slice_and_serve", 1)
    return p.episode_spec()


@pytest.fixture(autouse=True)
def _offline(monkeypatch):
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "HTTP_PROXY", "HTTPS_PROXY", "http_proxy", "https_proxy"):
        monkeypatch.delenv(name, raising=False)


def test_a_corrective_round_adds_the_missing_reachability_fact_and_replays_offline(spec, tmp_path):
    cassette = tmp_path / "episode.cassette"
    with FakeOpenAIServer() as server:
        server.push(BOXES, INIT, GOAL, "```pddl\n" + REVISED + "\n```")
        settings = MethodSettings(interpreter="vilain", model_flags={"base_url": server.base_url, "model": "fake-vlm"},
                                  cache_dir=str(tmp_path / "cache"), record=str(cassette))
        record = run_with(settings, spec, max_cp=3, seed=0)
        assert len(server.chat_requests) == 4  # detector, initial state, goal, reviser
        reviser_prompt = "\n".join(server.chat_requests[-1].texts())
    assert record.success and record.goal_reached_on_ground_truth
    assert len(record.attempts) == 2
    first, second = record.attempts
    assert first.feedback.source == "motion" and first.feedback.robot == "a_bot"
    assert "knife" in first.feedback.objects
    assert "a_bot failed to equip the knife" in reviser_prompt  # the rendered feedback reached the model
    assert "(CanNotReach a_bot knife knife_holder)" in second.problem_text
    assert any(s.startswith("(equip_tool b_bot") for s in record.plan)
    assert record.model_usage.totals.calls == 4
    assert sum(len(a.model_calls) for a in record.attempts) == 4

    # the server is gone: replay answers from the cassette and gives the same episode
    replayed = run_with(MethodSettings(interpreter="vilain", replay=str(cassette), model_flags={"model": "fake-vlm"}),
                        spec, max_cp=3, seed=0)

    def strip(rec):
        data = rec.to_dict()
        data.pop("time")
        data.pop("model_usage")
        for attempt in data["attempts"]:
            attempt.pop("time")
            attempt["stats"] = {k: v for k, v in attempt["stats"].items() if not k.endswith("_s") and k != "actions"}
            for call in attempt["model_calls"]:
                call.pop("cached", None)
        return data

    assert strip(replayed) == strip(record)


WRONG_PLAN = ["(pick a_bot cucumber tray)", "(place a_bot cucumber cutting_board)", "(fixture b_bot cucumber cutting_board)",
              "(equip_tool a_bot knife knife_holder cucumber)", "(slice a_bot knife cucumber cutting_board)",
              "(clean_up b_bot cucumber)", "(serve_food b_bot cucumber cutting_board bowl)"]
RIGHT_PLAN = ["(pick a_bot cucumber tray)", "(place a_bot cucumber cutting_board)", "(fixture a_bot cucumber cutting_board)",
              "(equip_tool b_bot knife knife_holder cucumber)", "(slice b_bot knife cucumber cutting_board)",
              "(clean_up a_bot cucumber)", "(serve_food a_bot cucumber cutting_board bowl)"]


def test_the_baseline_runs_the_same_corrective_loop_on_plans(spec, tmp_path):
    with FakeOpenAIServer() as server:
        server.push(BOXES, json.dumps({"plan": WRONG_PLAN}), json.dumps({"plan": RIGHT_PLAN}))
        settings = MethodSettings(method="baseline", interpreter="vilain",
                                  model_flags={"base_url": server.base_url, "model": "fake-vlm"}, cache_dir=None)
        record = run_with(settings, spec, max_cp=3, seed=0)
        reviser_prompt = "\n".join(server.chat_requests[-1].texts())
    assert record.method == "baseline" and record.success and record.goal_reached_on_ground_truth
    assert [a.plan for a in record.attempts] == [WRONG_PLAN, RIGHT_PLAN]
    first = record.attempts[0].feedback
    assert first.failed_action == "equip_tool" and first.robot == "a_bot" and first.reason == "no_ik"
    assert "a_bot failed to equip the knife" in reviser_prompt
    assert record.tp_attempts == 0 and record.mp_attempts == 2
