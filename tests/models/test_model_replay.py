"""Record calls to a real backend, then replay them with the server gone."""

from __future__ import annotations

import json

import pytest

from tests.support.openai_server import FakeOpenAIServer, Reply
from vilain_tamp.errors import InputError
from vilain_tamp.models import (
    CallLog,
    ModelConfig,
    ModelError,
    RecordingModel,
    ReplayMiss,
    ReplayModel,
    build_chat_model,
)


def comparable(response):
    return (response.text, response.model, response.usage, response.latency_s, response.request_key)


def test_record_then_replay_gives_identical_answers_offline(make_backend, make_request, tmp_path):
    cassette = tmp_path / "run.jsonl"
    requests = [make_request("objects?"), make_request("initial state?", purpose="initial_state_estimator"),
                make_request("goal?", purpose="goal_estimator")]
    with FakeOpenAIServer([Reply("a", 10, 1), Reply("b", 20, 2, delay_s=0.02), Reply("c", 30, 3)]) as server:
        recorder = RecordingModel(make_backend(server.base_url), cassette)
        live = [recorder.complete(r) for r in requests]
    assert len(cassette.read_text().splitlines()) == 3

    for _ in range(2):  # the server is stopped; two replays agree with the live run and each other
        replay = ReplayModel(cassette)
        replayed = [replay.complete(r) for r in requests]
        assert [comparable(r) for r in replayed] == [comparable(r) for r in live]
        assert all(r.cached for r in replayed)


def test_a_request_recorded_twice_replays_in_order(make_backend, make_request, tmp_path):
    cassette = tmp_path / "run.jsonl"
    request = make_request(temperature=1.0)
    with FakeOpenAIServer([Reply("first"), Reply("second")]) as server:
        recorder = RecordingModel(make_backend(server.base_url), cassette)
        recorder.complete(request)
        recorder.complete(request)
    replay = ReplayModel(cassette)
    assert [replay.complete(request).text for _ in range(3)] == ["first", "second", "second"]


def test_a_replay_miss_is_loud_and_names_purpose_and_key(make_backend, make_request, tmp_path):
    cassette = tmp_path / "run.jsonl"
    with FakeOpenAIServer([Reply("x")]) as server:
        RecordingModel(make_backend(server.base_url), cassette).complete(make_request())
    replay = ReplayModel(cassette)
    with pytest.raises(ReplayMiss) as caught:
        replay.complete(make_request("a question never recorded", purpose="goal_estimator"))
    error = caught.value
    assert isinstance(error, ModelError) and isinstance(error, InputError) and error.kind == "replay_miss"
    assert "'goal_estimator'" in str(error) and error.key in str(error) and len(error.key) == 64
    assert str(cassette) in str(error) and "\n" not in str(error)


def test_an_empty_cassette_misses_everything(make_request, tmp_path):
    cassette = tmp_path / "empty.jsonl"
    cassette.write_text("")
    with pytest.raises(ReplayMiss):
        ReplayModel(cassette).complete(make_request())


def test_a_missing_cassette_is_bad_input(tmp_path):
    with pytest.raises(InputError) as caught:
        ReplayModel(tmp_path / "nope.jsonl")
    assert "nope.jsonl" in str(caught.value)


def test_a_line_cut_short_is_skipped_and_the_rest_replays(make_backend, make_request, tmp_path):
    cassette = tmp_path / "run.jsonl"
    with FakeOpenAIServer([Reply("kept"), Reply("lost")]) as server:
        recorder = RecordingModel(make_backend(server.base_url), cassette)
        recorder.complete(make_request("one"))
        recorder.complete(make_request("two"))
    lines = cassette.read_text().splitlines()
    cassette.write_text(lines[0] + "\n" + lines[1][: len(lines[1]) // 2])
    replay = ReplayModel(cassette)
    assert replay.skipped_lines == 1 and len(replay) == 1
    assert replay.complete(make_request("one")).text == "kept"
    with pytest.raises(ReplayMiss):
        replay.complete(make_request("two"))


def test_cassette_lines_are_readable(make_backend, make_request, tmp_path):
    cassette = tmp_path / "run.jsonl"
    with FakeOpenAIServer([Reply("{}")]) as server:
        base_url = server.base_url
        RecordingModel(make_backend(base_url), cassette).complete(make_request("Slice the carrot."))
    (line,) = [json.loads(x) for x in cassette.read_text().splitlines()]
    assert line["request"]["purpose"] == "object_estimator"
    assert line["request"]["messages"][1]["parts"][0] == {"text": "Slice the carrot."}
    assert line["request"]["messages"][1]["parts"][1]["mime"] == "image/png"
    assert line["endpoint"]["base_url"] == base_url and line["response"]["text"] == "{}"


def test_the_factory_records_cache_hits_so_a_rerun_replays_completely(make_request, tmp_path):
    cassette, cache = tmp_path / "run.jsonl", tmp_path / "cache"
    with FakeOpenAIServer([Reply("only once")]) as server:
        config = ModelConfig(base_url=server.base_url, model="fake-vlm", max_retries=0)
        for _ in range(2):
            build_chat_model(config, cache_dir=cache, record_to=cassette).complete(make_request())
        assert len(server.chat_requests) == 1
    lines = [json.loads(x) for x in cassette.read_text().splitlines()]
    assert [x["was_cached"] for x in lines] == [False, True]

    log = CallLog()
    replay = build_chat_model(None, replay_from=cassette, log=log)  # no config, no key, no server
    assert replay.complete(make_request()).text == "only once"
    assert log.totals().cached_calls == 1 and log.totals().spent_prompt_tokens == 0


def test_one_cassette_can_hold_two_endpoints(make_backend, make_request, tmp_path):
    cassette = tmp_path / "run.jsonl"
    with FakeOpenAIServer([Reply("from main")]) as main, FakeOpenAIServer([Reply("from detector")]) as detector:
        RecordingModel(make_backend(main.base_url), cassette).complete(make_request("objects?"))
        RecordingModel(make_backend(detector.base_url), cassette).complete(make_request("boxes?"))
    replay = ReplayModel(cassette)
    assert replay.complete(make_request("objects?")).text == "from main"
    assert replay.complete(make_request("boxes?")).text == "from detector"
