"""Model calls are bounded in time, against a real server on 127.0.0.1 that misbehaves on purpose.

One HTTP request has a deadline for all of it (connect, send, status line, headers and the whole
body), so a server that trickles its answer a byte at a time cannot hold a run; an episode has a
budget of model time that every call draws from; a server's Retry-After is honoured only up to a
cap and only when the wait fits the time left. A dropped connection and bytes that are not HTTP
are retried like any connection failure and said in one line. Timed assertions are only "it ended
before the deadline plus generous slack".
"""

from __future__ import annotations

import time

import pytest

from tests.support.openai_server import Drop, Garbage, Hang, Reply, Trickle, rate_limited
from vilain_tamp.models import ModelConfig, ModelError, build_chat_model
from vilain_tamp.models.openai_compat import OpenAICompatModel

SLACK_S = 1.5  # generous: the machine is shared


def timed_failure(call) -> tuple[ModelError, float]:
    began = time.monotonic()
    with pytest.raises(ModelError) as caught:
        call()
    error = caught.value
    assert "\n" not in str(error)
    return error, time.monotonic() - began


@pytest.mark.parametrize("headers_first", [False, True], ids=["whole-response-trickles", "body-trickles"])
def test_a_trickling_server_hits_the_whole_request_deadline(openai_server, make_backend, make_request, headers_first):
    # 8 bytes every 0.3 s: each read returns quickly, the whole answer would take over 10 s
    openai_server.push(Trickle('{"objects": []}', interval_s=0.3, chunk=8, headers_first=headers_first))
    backend = make_backend(openai_server.base_url, timeout_s=1.0, max_retries=0)
    error, elapsed = timed_failure(lambda: backend.complete(make_request()))
    assert error.kind == "timeout" and "did not answer within 1 s" in str(error)
    assert elapsed < 1.0 + SLACK_S


def test_the_model_time_of_an_episode_is_bounded(openai_server, make_request):
    """A server that always answers too late: each attempt times out, and retries would go on for
    (max_retries + 1) x timeout_s per request; the episode's model-time budget ends it."""
    openai_server.default = Hang(5.0)
    config = ModelConfig(base_url=openai_server.base_url, model="fake-vlm", timeout_s=0.6, max_retries=10,
                         backoff_initial_s=0.01, backoff_max_s=0.01, episode_model_time_s=1.5)
    model = build_chat_model(config, environ={})
    try:
        error, elapsed = timed_failure(lambda: model.complete(make_request("first")))
        assert error.kind == "deadline" and "episode_model_time_s" in str(error) and "--model-timeout" in str(error)
        assert elapsed < 1.5 + SLACK_S
        asked = len(openai_server.chat_requests)
        assert 1 <= asked <= 3
        # the budget is spent: the next request of the episode fails at once, without calling out
        error, elapsed = timed_failure(lambda: model.complete(make_request("second")))
        assert error.kind == "deadline" and elapsed < 0.5
        assert len(openai_server.chat_requests) == asked
    finally:
        model.close()


def test_the_model_and_the_detector_of_an_episode_share_one_budget(openai_server, make_request):
    from vilain_tamp.models import ModelTimeBudget

    openai_server.default = Hang(5.0)
    config = ModelConfig(base_url=openai_server.base_url, model="fake-vlm", timeout_s=0.5, max_retries=0)
    budget = ModelTimeBudget(0.8)
    model = build_chat_model(config, environ={}, budget=budget)
    detector = build_chat_model(config.replace(model="fake-detector"), environ={}, budget=budget)
    try:
        assert timed_failure(lambda: detector.complete(make_request("boxes")))[0].kind == "timeout"
        error, elapsed = timed_failure(lambda: model.complete(make_request("init")))
        assert error.kind == "deadline" and elapsed < 0.3 + SLACK_S  # only what the detector left
        assert budget.remaining_s() == 0.0
    finally:
        model.close()
        detector.close()


def test_a_retry_after_beyond_the_cap_is_not_waited_out(openai_server, make_request):
    """`Retry-After: 3600` costs at most retry_after_cap_s of waiting per request, not an hour and not
    max_retries times the cap."""
    sleeps: list[float] = []
    openai_server.push(*[rate_limited(retry_after="3600")] * 4)
    config = ModelConfig(base_url=openai_server.base_url, model="fake-vlm", max_retries=3)
    backend = OpenAICompatModel(config, environ={}, sleep=sleeps.append)
    try:
        error, elapsed = timed_failure(lambda: backend.complete(make_request()))
    finally:
        backend.close()
    assert error.kind == "rate_limited" and "3600 s" in str(error) and "retry_after_cap_s" in str(error)
    assert sum(sleeps) <= config.retry_after_cap_s <= 30.0
    assert len(openai_server.chat_requests) <= 2


def test_a_retry_after_longer_than_the_time_left_ends_the_call_at_once(openai_server, make_request):
    sleeps: list[float] = []
    openai_server.push(rate_limited(retry_after="20"), Reply("{}"))
    config = ModelConfig(base_url=openai_server.base_url, model="fake-vlm", retry_after_cap_s=30.0,
                         episode_model_time_s=5.0)
    backend = OpenAICompatModel(config, environ={}, sleep=sleeps.append)
    try:
        error, _ = timed_failure(lambda: backend.complete(make_request()))
    finally:
        backend.close()
    assert error.kind == "rate_limited" and "20 s" in str(error) and "left" in str(error)
    assert sleeps == [] and len(openai_server.chat_requests) == 1


def test_a_retry_after_within_the_cap_and_the_time_left_is_honoured(openai_server, make_backend, make_request, sleeps):
    openai_server.push(rate_limited(retry_after="0.05"), Reply("{}"))
    response = make_backend(openai_server.base_url, retry_after_cap_s=1.0).complete(make_request())
    assert response.attempts == 2 and sleeps == [pytest.approx(0.05)]


def test_a_dropped_connection_is_retried(openai_server, make_backend, make_request):
    openai_server.push(Drop(), Reply('{"objects": []}'))
    response = make_backend(openai_server.base_url).complete(make_request())
    assert response.text == '{"objects": []}' and response.attempts == 2


def test_an_answer_that_is_not_http_is_one_clear_line(openai_server, make_backend, make_request):
    openai_server.push(Garbage(), Garbage(), Garbage(), Reply("never reached"))
    error, elapsed = timed_failure(lambda: make_backend(openai_server.base_url).complete(make_request()))
    assert error.kind == "endpoint" and error.attempts == 3
    assert "not HTTP" in str(error) and openai_server.base_url in str(error)
    assert elapsed < 2.0 + SLACK_S


def test_a_slow_answer_within_the_deadline_arrives(openai_server, make_backend, make_request):
    openai_server.push(Reply('{"objects": []}', delay_s=0.3))
    response = make_backend(openai_server.base_url, timeout_s=2.0, max_retries=0).complete(make_request())
    assert response.text == '{"objects": []}' and response.latency_s >= 0.3


def test_deadlines_are_settings_with_documented_defaults():
    config = ModelConfig(base_url="http://127.0.0.1:1/v1")
    assert (config.timeout_s, config.episode_model_time_s, config.retry_after_cap_s) == (120.0, 600.0, 30.0)
    with pytest.raises(Exception, match="episode_model_time_s must be positive"):
        ModelConfig(base_url="http://127.0.0.1:1/v1", episode_model_time_s=0)


def test_an_http_proxy_from_the_environment_is_used_and_bounded_too(openai_server, make_request, monkeypatch):
    """HTTP_PROXY is honoured (the request goes to the proxy in absolute form, here the fake server
    itself on 127.0.0.1, so nothing leaves the machine), with the same deadline."""
    monkeypatch.setenv("HTTP_PROXY", openai_server.url)
    monkeypatch.setenv("NO_PROXY", "")
    openai_server.push(Reply('{"objects": []}'), Trickle("{}", interval_s=0.3, chunk=8))
    config = ModelConfig(base_url="http://models.invalid/v1", model="fake-vlm", timeout_s=1.0, max_retries=0)
    with pytest.warns(UserWarning, match="plain HTTP"):
        backend = OpenAICompatModel(config, environ={"OPENAI_API_KEY": "sk-test-proxy-0123456789abcdef"})
    try:
        assert backend.complete(make_request()).text == '{"objects": []}'
        assert openai_server.chat_requests[0].target == "http://models.invalid/v1/chat/completions"
        error, elapsed = timed_failure(lambda: backend.complete(make_request("again")))
        assert error.kind == "timeout" and elapsed < 1.0 + SLACK_S
    finally:
        backend.close()
