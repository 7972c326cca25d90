"""Record an episode's model calls to a cassette, then replay it with the server gone."""

from __future__ import annotations

import dataclasses

import pytest

from tests.support.openai_server import FakeOpenAIServer
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import History
from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
from vilain_tamp.models import ReplayMiss, build_chat_model


def without_cached(interpretation):
    """Everything but the `cached` flags, which say whether a model was called (replays never call one)."""
    calls = [{k: v for k, v in call.items() if k != "cached"} for call in interpretation.model_calls]
    return dataclasses.replace(interpretation, model_calls=calls)


FEEDBACK = Feedback("motion", "motion_failure", "", " 4) equip_tool a_bot knife knife_holder carrot [FAILURE]",
                    "Motion planning has failed.\na_bot failed to equip the knife from the knife_holder.")


def test_a_recorded_episode_replays_identically_offline(make_model, observation, knowledge, answers, tmp_path):
    cassette = tmp_path / "episode.jsonl"
    hallucinated = answers.init_plain[:-1] + "    (At spoon plate)\n)"  # a retry is recorded too
    with FakeOpenAIServer([answers.boxes, hallucinated, answers.init, answers.goal]) as server:
        interpreter = ViLaInInterpreter(make_model(server.base_url, record_to=cassette))
        initial_live = interpreter.initial("Slice the carrot.", observation, knowledge)
        server.push(initial_live.problem_text.replace("  (:init\n", "  (:init\n    (CanNotReach a_bot knife knife_holder)\n"))
        revised_live = interpreter.revise(initial_live.context, FEEDBACK, History())
    assert revised_live.error is None and "CanNotReach" in revised_live.problem_text
    assert len(cassette.read_text().splitlines()) == 5
    live = (initial_live, revised_live)

    replaying = ViLaInInterpreter(build_chat_model(None, replay_from=cassette), model_name="fake-vlm")
    initial_replayed = replaying.initial("Slice the carrot.", observation, knowledge)
    replayed = (initial_replayed, replaying.revise(initial_replayed.context, FEEDBACK, History()))

    assert [without_cached(r) for r in replayed] == [without_cached(r) for r in live]
    assert all(call["cached"] for r in replayed for call in r.model_calls)
    assert not any(call["cached"] for r in live for call in r.model_calls)
    assert replayed[0].model_time_s == live[0].model_time_s  # recorded latencies, not the replay's


def test_a_replay_that_asks_something_new_is_loud(make_model, observation, knowledge, answers, tmp_path):
    cassette = tmp_path / "episode.jsonl"
    with FakeOpenAIServer([answers.boxes, answers.init, answers.goal]) as server:
        ViLaInInterpreter(make_model(server.base_url, record_to=cassette)).initial("Slice the carrot.", observation, knowledge)
    replay = ViLaInInterpreter(build_chat_model(None, replay_from=cassette), model_name="fake-vlm")
    with pytest.raises(ReplayMiss) as caught:
        replay.initial("Slice the cucumber.", observation, knowledge)  # a different goal prompt
    assert caught.value.purpose == "goal_estimator"
    assert [c["accepted"] for c in caught.value.model_calls] == [True, True, False]


def test_a_replayed_model_needs_its_model_name(tmp_path):
    cassette = tmp_path / "empty.jsonl"
    cassette.write_text("")
    with pytest.raises(ValueError, match="model_name"):
        ViLaInInterpreter(build_chat_model(None, replay_from=cassette))
