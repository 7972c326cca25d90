"""Failures through the real openai client: retries, backoff and one clear line per cause."""

from __future__ import annotations

import json

import pytest

from tests.support.openai_server import (
    FakeOpenAIServer,
    Hang,
    Malformed,
    Reply,
    bad_request,
    closed_port,
    forbidden,
    model_not_found,
    rate_limited,
    server_error,
    unauthorized,
)
from vilain_tamp.models import ModelConfig, ModelError
from vilain_tamp.models.openai_compat import OpenAICompatModel


def fail(model, request) -> ModelError:
    with pytest.raises(ModelError) as caught:
        model.complete(request)
    error = caught.value
    assert "\n" not in str(error) and len(str(error)) < 600
    return error


def test_429_then_success_retries_and_honours_a_capped_retry_after(openai_server, make_backend, make_request, sleeps):
    openai_server.push(rate_limited(retry_after="30"), Reply("{}"))
    backend = make_backend(openai_server.base_url, retry_after_cap_s=0.02)
    response = backend.complete(make_request())
    assert response.text == "{}" and response.attempts == 2
    assert len(openai_server.chat_requests) == 2
    assert sleeps == [0.02]  # the server's 30 s, capped


@pytest.mark.parametrize(
    ("step", "expected"),
    [(rate_limited(retry_after="0.03"), 0.03), (rate_limited(retry_after=None, retry_after_ms="40"), 0.04)],
)
def test_retry_after_below_the_cap_is_honoured(openai_server, make_backend, make_request, sleeps, step, expected):
    openai_server.push(step, Reply("{}"))
    make_backend(openai_server.base_url, retry_after_cap_s=1.0).complete(make_request())
    assert sleeps == [pytest.approx(expected)]


def test_rate_limited_after_all_retries(openai_server, make_backend, make_request, sleeps):
    openai_server.push(*[rate_limited(retry_after=None)] * 3)
    error = fail(make_backend(openai_server.base_url), make_request())
    assert error.kind == "rate_limited" and error.attempts == 3 and error.status == 429
    assert "rate-limited" in str(error) and "after 3 attempts" in str(error)
    assert sleeps == [0.01, 0.02]  # exponential backoff without Retry-After


def test_500_until_the_retries_run_out(openai_server, make_backend, make_request, sleeps):
    openai_server.push(*[server_error(500)] * 3, Reply("never reached"))
    error = fail(make_backend(openai_server.base_url, max_retries=2), make_request())
    assert error.kind == "server_error" and error.attempts == 3
    assert str(error).startswith(f"the model endpoint {openai_server.base_url} failed with HTTP 500 after 3 attempts")
    assert len(openai_server.chat_requests) == 3 and openai_server.remaining == 1
    assert sleeps == [0.01, 0.02]


def test_a_503_then_success(openai_server, make_backend, make_request):
    openai_server.push(server_error(503), Reply("{}"))
    assert make_backend(openai_server.base_url).complete(make_request()).attempts == 2


@pytest.mark.parametrize("step", [unauthorized(echo_key=True), forbidden()])
def test_rejected_key_is_reported_without_the_key_and_not_retried(openai_server, make_backend, make_request, step):
    key = "sk-test-wrong-key-0123456789abcdef"
    openai_server.push(step, Reply("never reached"))
    backend = make_backend(openai_server.base_url, environ={"OPENAI_API_KEY": key})
    error = fail(backend, make_request())
    assert error.kind == "auth" and error.status == step.status
    assert "OPENAI_API_KEY" in str(error)
    assert key not in str(error) and key[-16:] not in str(error) and key not in repr(error)
    assert openai_server.chat_requests[0].bearer_matches(key)
    assert len(openai_server.chat_requests) == 1


def test_unknown_model_names_the_model(openai_server, make_backend, make_request):
    openai_server.push(model_not_found())
    error = fail(make_backend(openai_server.base_url), make_request(model="qwen2.5-vl-typo"))
    assert error.kind == "model_not_found" and error.status == 404
    assert "model 'qwen2.5-vl-typo' not found" in str(error)
    assert len(openai_server.chat_requests) == 1


def test_base_url_without_v1_is_an_endpoint_error(openai_server, make_backend, make_request):
    error = fail(make_backend(openai_server.url), make_request())  # POSTs to /chat/completions
    assert error.kind == "endpoint" and "/v1" in str(error)


def test_bad_request_is_not_retried(openai_server, make_backend, make_request, sleeps):
    openai_server.push(bad_request("messages: too long"), Reply("never reached"))
    error = fail(make_backend(openai_server.base_url), make_request())
    assert error.kind == "bad_request" and "messages: too long" in str(error)
    assert sleeps == [] and len(openai_server.chat_requests) == 1


def test_connection_refused_is_an_endpoint_error_after_retries(make_backend, make_request, sleeps):
    base_url = f"http://127.0.0.1:{closed_port()}/v1"
    error = fail(make_backend(base_url), make_request())
    assert error.kind == "endpoint" and error.attempts == 3
    assert str(error) == (
        f"cannot reach the model endpoint {base_url} (connection refused) after 3 attempts;"
        " check base_url or OPENAI_BASE_URL"
    )
    assert len(sleeps) == 2


def test_a_hanging_server_hits_the_time_out(openai_server, make_backend, make_request):
    openai_server.push(Hang(5.0), Reply("never reached"))
    error = fail(make_backend(openai_server.base_url, timeout_s=0.5, max_retries=0), make_request())
    assert error.kind == "timeout"
    assert "did not answer within 0.5 s" in str(error) and "timeout_s" in str(error)


def test_a_time_out_is_retried(openai_server, make_backend, make_request):
    openai_server.push(Hang(5.0), Reply("{}"))
    response = make_backend(openai_server.base_url, timeout_s=0.5, max_retries=1).complete(make_request())
    assert response.attempts == 2 and response.latency_s >= 0.5


@pytest.mark.parametrize(
    ("body", "says"),
    [
        ('{"id": "x", "choices": [ {"mess', "not JSON"),
        ("[1, 2, 3]", "not a JSON object"),
        ('{"id": "x", "object": "chat.completion", "choices": []}', "no choices"),
        ('{"choices": [{"index": 0, "message": {"role": "assistant", "content": null}}]}', "no text content"),
        ('{"choices": [{"index": 0, "message": {"role": "assistant", "content": 42}}]}', "no text content"),
        ('{"choices": ["text"]}', "no message"),
        ('{"error": {"message": "upstream exploded"}}', "upstream exploded"),
    ],
)
def test_malformed_bodies_are_one_clear_line(openai_server, make_backend, make_request, body, says):
    openai_server.push(Malformed(body), Reply("never reached"))
    error = fail(make_backend(openai_server.base_url), make_request())
    assert error.kind == "malformed_response" and says in str(error)
    assert str(error).startswith(f"malformed response from {openai_server.base_url}")
    assert len(openai_server.chat_requests) == 1


def test_an_html_error_page_is_reported(openai_server, make_backend, make_request):
    openai_server.push(*[Malformed("<html><body>Bad Gateway</body></html>", status=502, content_type="text/html")] * 3)
    error = fail(make_backend(openai_server.base_url), make_request())
    assert error.kind == "server_error" and "HTTP 502" in str(error)


def test_untrusted_fields_are_sanitised(openai_server, make_backend, make_request):
    body = {
        "model": "m" * 5000,
        "choices": [{"message": {"content": "ok"}, "finish_reason": ["odd"]}],
        "usage": {"prompt_tokens": -4, "completion_tokens": True},
    }
    openai_server.push(Malformed(json.dumps(body)))
    response = make_backend(openai_server.base_url).complete(make_request())
    assert response.text == "ok" and len(response.model) == 200 and response.finish_reason is None
    assert (response.usage.prompt_tokens, response.usage.completion_tokens) == (0, 0)


def test_a_missing_key_for_a_remote_endpoint_names_the_variable():
    config = ModelConfig(base_url="https://models.example.org/v1", api_key_env="MY_VLM_KEY")
    with pytest.raises(ModelError) as caught:
        OpenAICompatModel(config, environ={})
    assert caught.value.kind == "auth"
    assert str(caught.value) == "no API key for https://models.example.org/v1: set the environment variable MY_VLM_KEY"


def test_a_local_endpoint_gets_a_placeholder_key(make_request):
    with FakeOpenAIServer([Reply("{}")]) as server:
        backend = OpenAICompatModel(ModelConfig(base_url=server.base_url, model="fake-vlm"), environ={})
        backend.complete(make_request())
        backend.close()
        assert server.chat_requests[0].authorization_sent
