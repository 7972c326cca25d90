"""The records, keys, backoff and the scripted model, without a server."""

from __future__ import annotations

from email.utils import formatdate
from pathlib import Path

import pytest

from tests.support.images import tiny_png
from vilain_tamp.errors import InputError
from vilain_tamp.models import (
    CallLog,
    ChatMessage,
    ChatRequest,
    ChatResponse,
    ImagePart,
    LoggingModel,
    ModelError,
    ScriptedModel,
    TextPart,
    Usage,
    request_key,
)
from vilain_tamp.models.backoff import RetryPolicy, parse_retry_after


def test_message_parts_are_coerced_and_checked(tmp_path):
    path = tmp_path / "scene.png"
    path.write_bytes(tiny_png())
    message = ChatMessage.user("look", tiny_png(), path)
    assert [type(p) for p in message.parts] == [TextPart, ImagePart, ImagePart]
    assert message.images[1].path == str(path) and message.text == "look"
    with pytest.raises(InputError):
        ChatMessage.system("x", tiny_png())  # images only from the user
    with pytest.raises(InputError):
        ChatMessage("tool", "x")
    with pytest.raises(InputError):
        ChatMessage.user()


def test_images_are_sniffed_and_shown_without_their_bytes(tmp_path):
    image = ImagePart(tiny_png())
    assert image.mime_type == "image/png"
    assert "bytes" in repr(image) and "\\x89" not in repr(image)
    assert ImagePart(b"\xff\xd8\xff\xe0rest").mime_type == "image/jpeg"
    with pytest.raises(InputError):
        ImagePart(b"GIF? no, text")
    with pytest.raises(InputError) as caught:
        ImagePart.from_path(tmp_path / "missing.png")
    assert "missing.png" in str(caught.value)
    with pytest.raises(InputError):
        ChatMessage.user(Path(tmp_path / "missing.png"))


@pytest.mark.parametrize(
    "fields",
    [{"model": ""}, {"temperature": 3.0}, {"temperature": True}, {"max_tokens": 0}, {"seed": "7"},
     {"json_schema": "{}"}, {"schema_name": "has space"}, {"messages": []}],
)
def test_bad_requests_are_input_errors(fields):
    base = {"model": "m", "messages": [ChatMessage.user("hi")]}
    with pytest.raises(InputError):
        ChatRequest(**{**base, **fields})


def test_keys_are_stable_and_ignore_only_the_purpose():
    def request(**kw):
        return ChatRequest(**{"model": "m", "messages": [ChatMessage.user("hi", tiny_png())], **kw})

    identity = {"backend": "x"}
    assert request_key(request(), identity) == request_key(request(purpose="other"), identity)
    assert request_key(request(temperature=0), identity) == request_key(request(temperature=0.0), identity)
    assert request_key(request(), identity) != request_key(request(seed=1), identity)
    with pytest.raises(InputError):
        request_key(request(json_schema={"bad": {1, 2}}), identity)


def test_responses_round_trip_and_reject_junk():
    response = ChatResponse("t", "m", Usage(3, 4), 0.25, False, "k", "stop", 2)
    again = ChatResponse.from_dict(response.to_dict(), cached=True)
    assert again.cached and again.to_dict() == response.to_dict() and again.usage.total_tokens == 7
    for junk in (None, {}, {**response.to_dict(), "latency_s": -1}, {**response.to_dict(), "attempts": True}):
        with pytest.raises(ValueError):
            ChatResponse.from_dict(junk, cached=True)


def test_model_errors_have_known_kinds_and_one_line():
    error = ModelError("timeout", "no answer\n  within 1 s", attempts=2)
    assert str(error) == "no answer within 1 s" and error.to_dict()["attempts"] == 2
    with pytest.raises(ValueError):
        ModelError("oops", "x")


def test_backoff_is_exponential_capped_and_deterministic():
    policy = RetryPolicy(initial_s=0.5, max_s=3.0, retry_after_cap_s=10.0)
    assert [policy.delay(n) for n in (1, 2, 3, 4, 5)] == [0.5, 1.0, 2.0, 3.0, 3.0]
    assert policy.delay(1, retry_after=60.0) == 10.0 and policy.delay(1, retry_after=0.2) == 0.2
    jittery = RetryPolicy(initial_s=1.0, jitter=0.5)
    assert jittery.delay(1, salt="a") == jittery.delay(1, salt="a")
    assert 1.0 <= jittery.delay(1, salt="a") <= 1.5 and jittery.delay(1, salt="a") != jittery.delay(1, salt="b")


def test_retry_after_headers_are_parsed_defensively():
    assert parse_retry_after({"Retry-After": "2"}) == 2.0
    assert parse_retry_after({"retry-after-ms": "250", "retry-after": "9"}) == 0.25
    assert parse_retry_after({"Retry-After": formatdate(1000.0 + 5, usegmt=True)}, now=1000.0) == pytest.approx(5.0)
    for junk in ({"Retry-After": "soon"}, {"Retry-After": "-3"}, {"Retry-After": "nan"}, {}, None):
        assert parse_retry_after(junk) is None


def test_the_scripted_model_answers_in_turn_and_logs_like_a_real_one():
    model = ScriptedModel(["(define (problem p))", lambda r: r.purpose, ModelError("timeout", "scripted")])
    log = CallLog()
    logged = LoggingModel(model, log)
    request = ChatRequest(model="m", messages=[ChatMessage.user("two words")], purpose="goal_estimator")
    assert logged.complete(request).text == "(define (problem p))"
    assert logged.complete(request).text == "goal_estimator"
    with pytest.raises(ModelError):
        logged.complete(request)
    with pytest.raises(ModelError) as caught:
        logged.complete(request)
    assert caught.value.kind == "script_exhausted" and "goal_estimator" in str(caught.value)
    assert len(model.requests) == 4
    totals = log.totals()
    assert (totals.calls, totals.failed_calls, totals.prompt_tokens) == (4, 2, 4)


def test_a_scripted_function_answers_everything():
    model = ScriptedModel(lambda r: r.messages[-1].text.upper())
    request = ChatRequest(model="m", messages=[ChatMessage.user("hi")])
    assert [model.complete(request).text for _ in range(3)] == ["HI"] * 3
