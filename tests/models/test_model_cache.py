"""The on-disk cache in front of a real backend: reruns cost nothing, any change misses."""

from __future__ import annotations

import dataclasses
import json
import multiprocessing

import pytest

from tests.support.images import tiny_png
from tests.support.openai_server import FakeOpenAIServer, Reply
from vilain_tamp.models import CachingModel, ChatResponse, ResponseCache, Usage, request_key


def entry_files(cache_dir):
    return sorted(p for p in cache_dir.rglob("*") if p.is_file())


def test_a_rerun_is_answered_from_the_cache(openai_server, make_backend, make_request, tmp_path):
    openai_server.push(Reply('{"objects": []}', prompt_tokens=50, completion_tokens=4, delay_s=0.05))
    model = CachingModel(make_backend(openai_server.base_url), tmp_path / "cache")

    first = model.complete(make_request())
    again = model.complete(make_request(purpose="another_stage"))  # purpose is not part of the key

    assert len(openai_server.chat_requests) == 1
    assert first.cached is False and again.cached is True
    assert again.text == first.text and again.usage == first.usage and again.request_key == first.request_key
    assert again.latency_s == first.latency_s >= 0.05  # the original call's latency is kept
    assert (model.hits, model.misses) == (1, 1)


def test_the_cache_survives_the_process_and_the_server(make_backend, make_request, tmp_path):
    with FakeOpenAIServer([Reply("remembered")]) as server:
        backend = make_backend(server.base_url)
        CachingModel(backend, tmp_path).complete(make_request())
    # server stopped: a fresh wrapper over the same directory still answers
    response = CachingModel(backend, tmp_path).complete(make_request())
    assert response.text == "remembered" and response.cached


@pytest.mark.parametrize(
    "change",
    [
        {"temperature": 0.5},
        {"seed": 8},
        {"max_tokens": 255},
        {"json_schema": {"type": "object"}},
        {"json_schema": None},
        {"schema_name": "objects"},
        {"model": "other-vlm"},
        {"text": "List the objects on the table!"},
        {"image": tiny_png((200, 30, 31))},  # one byte of one pixel differs
    ],
    ids=lambda change: next(iter(change)),
)
def test_any_change_to_the_request_misses(make_backend, make_request, tmp_path, change):
    with FakeOpenAIServer(default=Reply("{}")) as server:
        model = CachingModel(make_backend(server.base_url), tmp_path)
        model.complete(make_request())
        model.complete(make_request(**change))
        assert len(server.chat_requests) == 2
        model.complete(make_request(**change))
        assert len(server.chat_requests) == 2
    assert len(entry_files(tmp_path)) == 2


def test_the_endpoint_and_answer_format_are_part_of_the_key(make_request):
    request = make_request()
    base = {"backend": "openai_compat", "base_url": "http://127.0.0.1:1/v1", "response_format": "json_schema"}
    assert request_key(request, base) == request_key(make_request(), dict(base))
    assert request_key(request, base) != request_key(request, {**base, "base_url": "http://127.0.0.1:2/v1"})
    assert request_key(request, base) != request_key(request, {**base, "response_format": "json_object"})


def test_a_corrupt_entry_is_ignored_and_overwritten(openai_server, make_backend, make_request, tmp_path):
    openai_server.push(Reply("first"), Reply("second"))
    model = CachingModel(make_backend(openai_server.base_url), tmp_path)
    model.complete(make_request())
    (entry,) = entry_files(tmp_path)
    entry.write_text('{"v": 1, "key": "trunc', encoding="utf-8")

    response = model.complete(make_request())

    assert response.text == "second" and not response.cached
    assert json.loads(entry.read_text(encoding="utf-8"))["response"]["text"] == "second"
    assert model.complete(make_request()).cached


@pytest.mark.parametrize(
    "damage",
    [
        lambda e: {**e, "key": "0" * 64},
        lambda e: {**e, "v": 99},
        lambda e: {**e, "response": {**e["response"], "text": 5}},
        lambda e: {**e, "response": {**e["response"], "usage": {"prompt_tokens": -1, "completion_tokens": 0}}},
        lambda e: [e],
    ],
)
def test_entries_that_do_not_check_out_are_misses(tmp_path, damage):
    cache = ResponseCache(tmp_path)
    key = "ab" * 32
    cache.put(key, ChatResponse("t", "m", Usage(1, 2), 0.5, False, key))
    assert cache.get(key) is not None
    path = cache.path_for(key)
    path.write_text(json.dumps(damage(json.loads(path.read_text()))), encoding="utf-8")
    assert cache.get(key) is None


def test_entries_are_readable_and_leave_no_temporary_files(openai_server, make_backend, make_request, tmp_path):
    openai_server.push(Reply('{"objects": ["apple"]}'))
    CachingModel(make_backend(openai_server.base_url), tmp_path).complete(make_request())
    (entry,) = entry_files(tmp_path)
    data = json.loads(entry.read_text(encoding="utf-8"))
    assert entry.name == f"{data['key']}.json" and entry.parent.name == data["key"][:2]
    assert data["request"]["purpose"] == "object_estimator"
    assert data["request"]["messages"][1]["parts"][1]["image"].startswith("sha256:")
    assert data["response"]["text"] == '{"objects": ["apple"]}'


def _hammer(directory: str, key: str, worker: int, rounds: int, queue) -> None:
    cache = ResponseCache(directory)
    seen_bad = 0
    for i in range(rounds):
        text = f"worker {worker} round {i} " + "x" * 5000
        cache.put(key, ChatResponse(text, "m", Usage(1, 1), 0.1, False, key))
        got = cache.get(key)
        if got is None or not got.text.startswith("worker "):
            seen_bad += 1
    queue.put(seen_bad)


def test_several_processes_can_write_the_same_entry(tmp_path):
    context = multiprocessing.get_context("fork")
    queue = context.Queue()
    key = "cd" * 32
    workers = [context.Process(target=_hammer, args=(str(tmp_path), key, w, 40, queue)) for w in range(3)]
    for process in workers:
        process.start()
    results = [queue.get(timeout=30) for _ in workers]
    for process in workers:
        process.join(timeout=30)
    assert results == [0, 0, 0]  # every read saw a whole entry
    assert [p.name for p in entry_files(tmp_path)] == [f"{key}.json"]
    assert ResponseCache(tmp_path).get(key).text.startswith("worker ")


def test_cached_answers_carry_their_own_key(make_request, tmp_path):
    cache = ResponseCache(tmp_path)
    key = request_key(make_request(), {"backend": "x"})
    cache.put(key, dataclasses.replace(ChatResponse("t", "m", Usage(), 0.0, False, "stale"), request_key="other"))
    assert cache.get(key).request_key == key
