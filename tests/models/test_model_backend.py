"""Good calls through the real openai client against the fake server: wire format and records."""

from __future__ import annotations

import base64
import json

import openai
import pytest

from tests.support.images import tiny_png
from tests.support.openai_server import FakeOpenAIServer, Malformed, Reply, bad_request
from vilain_tamp.models import CallLog, ChatMessage, ChatRequest, ImagePart, LoggingModel, ModelError, request_key


def test_text_and_png_reach_the_server_as_a_data_url_with_the_schema(openai_server, make_backend, make_request, answer_schema):
    image = tiny_png((10, 200, 30))
    openai_server.push(Reply('{"objects": ["carrot", "bowl"]}', prompt_tokens=120, completion_tokens=9))
    backend = make_backend(openai_server.base_url)
    request = make_request("Which objects?", image)

    response = backend.complete(request)

    assert response.text == '{"objects": ["carrot", "bowl"]}'
    assert response.model == "fake-vlm" and response.finish_reason == "stop"
    assert response.cached is False and response.attempts == 1
    assert response.request_key == request_key(request, backend.identity())
    (seen,) = openai_server.chat_requests
    assert seen.authorization_sent
    assert seen.model == "fake-vlm"
    assert [m["role"] for m in seen.messages] == ["system", "user"]
    assert seen.texts() == ["You name the objects in a kitchen scene.", "Which objects?"]
    (url,) = seen.image_urls()
    assert url == "data:image/png;base64," + base64.b64encode(image).decode()
    assert seen.images() == [image]
    assert seen.response_format == {
        "type": "json_schema",
        "json_schema": {"name": "answer", "schema": answer_schema, "strict": False},
    }
    assert seen.body["temperature"] == 0.0
    assert seen.body["seed"] == 7 and seen.body["max_tokens"] == 256


def test_usage_and_latency_are_recorded_per_call_and_in_totals(openai_server, make_backend, make_request):
    openai_server.push(Reply("a", prompt_tokens=100, completion_tokens=5, delay_s=0.05), Reply("b", 40, 2))
    log = CallLog()
    model = LoggingModel(make_backend(openai_server.base_url), log)

    first = model.complete(make_request("one"))
    second = model.complete(make_request("two", purpose="goal_estimator"))

    assert (first.usage.prompt_tokens, first.usage.completion_tokens) == (100, 5)
    assert first.latency_s >= 0.05 and second.latency_s > 0
    records = log.records
    assert [(r.purpose, r.prompt_tokens, r.completion_tokens, r.cached) for r in records] == [
        ("object_estimator", 100, 5, False),
        ("goal_estimator", 40, 2, False),
    ]
    assert records[0].latency_s == first.latency_s
    totals = log.totals()
    assert (totals.calls, totals.cached_calls, totals.failed_calls) == (2, 0, 0)
    assert (totals.spent_prompt_tokens, totals.spent_completion_tokens) == (140, 7)
    assert totals.live_latency_s == pytest.approx(first.latency_s + second.latency_s)
    assert totals.by_purpose == {"object_estimator": 1, "goal_estimator": 1}


def test_failed_calls_are_logged_with_their_kind(openai_server, make_backend, make_request):
    openai_server.push(bad_request("nope"))
    log = CallLog()
    with pytest.raises(ModelError):
        LoggingModel(make_backend(openai_server.base_url), log).complete(make_request())
    (record,) = log.records
    assert record.error_kind == "bad_request" and not record.ok
    assert log.totals().failed_calls == 1


@pytest.mark.parametrize("schema_in_prompt", [True, False])
def test_json_object_mode_sends_json_object_and_states_the_schema(
    openai_server, make_backend, make_request, answer_schema, schema_in_prompt
):
    openai_server.push(Reply("{}"))
    backend = make_backend(openai_server.base_url, response_format="json_object", schema_in_prompt=schema_in_prompt)
    backend.complete(make_request())
    (seen,) = openai_server.chat_requests
    assert seen.response_format == {"type": "json_object"}
    system = seen.messages[0]["content"]
    assert (json.dumps(answer_schema, sort_keys=True) in system) is schema_in_prompt


def test_plain_mode_sends_no_response_format(openai_server, make_backend, make_request):
    openai_server.push(Reply("{}"))
    make_backend(openai_server.base_url, response_format="none").complete(make_request())
    (seen,) = openai_server.chat_requests
    assert "response_format" not in seen.body
    assert "JSON Schema" in seen.messages[0]["content"]


def test_auto_mode_steps_down_when_the_server_rejects_json_schema(openai_server, make_backend, make_request):
    openai_server.push(
        bad_request("response_format type json_schema is not supported"), Reply("{}"), Reply("{}")
    )
    backend = make_backend(openai_server.base_url, response_format="auto")
    backend.complete(make_request("first"))
    backend.complete(make_request("second"))
    formats = [r.response_format for r in openai_server.chat_requests]
    assert formats[0]["type"] == "json_schema"
    assert formats[1:] == [{"type": "json_object"}, {"type": "json_object"}]  # sticky
    assert backend.response_mode == "json_object"


def test_a_rejected_schema_without_auto_says_what_to_set(openai_server, make_backend, make_request):
    openai_server.push(bad_request("Unknown parameter: response_format.json_schema"))
    with pytest.raises(ModelError) as caught:
        make_backend(openai_server.base_url).complete(make_request())
    assert caught.value.kind == "bad_request"
    assert 'response_format = "json_object"' in str(caught.value)
    assert len(openai_server.chat_requests) == 1  # 400 is not retried


def test_requests_without_schema_or_limits_send_only_what_is_set(openai_server, make_backend):
    openai_server.push(Reply("hello"))
    request = ChatRequest(model="fake-vlm", messages=[ChatMessage.user("hi")])
    make_backend(openai_server.base_url).complete(request)
    (seen,) = openai_server.chat_requests
    assert seen.messages == [{"role": "user", "content": "hi"}]
    assert not {"response_format", "seed", "max_tokens"} & set(seen.body)


def test_newer_models_can_get_max_completion_tokens(openai_server, make_backend, make_request):
    openai_server.push(Reply("{}"))
    make_backend(openai_server.base_url, max_tokens_param="max_completion_tokens").complete(make_request())
    body = openai_server.chat_requests[0].body
    assert body["max_completion_tokens"] == 256 and "max_tokens" not in body


def test_images_from_files_and_detail(openai_server, make_backend, tmp_path):
    path = tmp_path / "scene.png"
    path.write_bytes(tiny_png((1, 2, 3)))
    openai_server.push(Reply("ok"))
    request = ChatRequest(
        model="fake-vlm", messages=[ChatMessage.user("look", ImagePart.from_path(path, detail="low"), path)]
    )
    make_backend(openai_server.base_url).complete(request)
    parts = openai_server.chat_requests[0].messages[0]["content"]
    assert [p["type"] for p in parts] == ["text", "image_url", "image_url"]
    assert parts[1]["image_url"]["detail"] == "low" and "detail" not in parts[2]["image_url"]
    assert openai_server.chat_requests[0].images() == [path.read_bytes()] * 2


def test_extra_body_fields_are_sent(openai_server, make_backend, make_request):
    openai_server.push(Reply("{}"))
    make_backend(openai_server.base_url, extra_body={"top_k": 1}).complete(make_request())
    assert openai_server.chat_requests[0].body["top_k"] == 1


def test_a_refusal_is_its_own_kind(openai_server, make_backend, make_request):
    body = {"choices": [{"index": 0, "message": {"role": "assistant", "content": None, "refusal": "I can't."}}]}
    openai_server.push(Malformed(json.dumps(body)))
    with pytest.raises(ModelError) as caught:
        make_backend(openai_server.base_url).complete(make_request())
    assert caught.value.kind == "refused" and "object_estimator" in str(caught.value)


def test_the_fake_server_lists_models_to_the_real_client(openai_server):
    client = openai.OpenAI(base_url=openai_server.base_url, api_key="x", max_retries=0, timeout=2)
    try:
        assert [m.id for m in client.models.list()] == ["fake-model"]
    finally:
        client.close()


def test_the_fake_server_answers_unknown_script_state_clearly(make_backend, make_request):
    with FakeOpenAIServer() as server:  # nothing scripted
        with pytest.raises(ModelError) as caught:
            make_backend(server.base_url).complete(make_request())
    assert "no scripted step left" in str(caught.value)
