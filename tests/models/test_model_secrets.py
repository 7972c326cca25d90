"""A sentinel key goes to the server, and nowhere else: not to caches, cassettes, logs or errors."""

from __future__ import annotations

import json

import pytest
from tests.support.openai_server import FakeOpenAIServer, Hang, Malformed, Reply, server_error, unauthorized

from vilain_tamp.errors import InputError
from vilain_tamp.models import CallLog, ModelConfig, ModelError, build_chat_model, resolve_model_settings

SENTINEL_KEY = "sk-test-SENTINEL-7f3a9c2e41d8b6055e"


def fragments(key: str) -> list[str]:
    """The key and long pieces of it, any of which would be a leak."""
    return [key, key[-12:], key[:16], key[8:24]]


def assert_clean(text: str) -> None:
    for fragment in fragments(SENTINEL_KEY):
        assert fragment not in text


def test_the_key_never_leaves_the_request_header(make_request, tmp_path, monkeypatch):
    monkeypatch.setenv("VILAIN_TEST_KEY", SENTINEL_KEY)
    cache, cassette = tmp_path / "cache", tmp_path / "run.jsonl"
    steps = [Reply('{"objects": ["knife"]}'), unauthorized(echo_key=True), *[server_error(500)] * 2, Hang(5), Hang(5)]
    errors: list[ModelError] = []
    log = CallLog()
    with FakeOpenAIServer(steps) as server:
        config = ModelConfig(
            base_url=server.base_url, model="fake-vlm", api_key_env="VILAIN_TEST_KEY",
            max_retries=1, backoff_initial_s=0.001, timeout_s=0.3,
        )
        model = build_chat_model(config, cache_dir=cache, record_to=cassette, log=log)
        model.complete(make_request("one"))
        for text in ("two", "three", "four"):
            with pytest.raises(ModelError) as caught:
                model.complete(make_request(text))
            errors.append(caught.value)
        model.complete(make_request("one"))  # a cache hit, recorded too
        assert server.chat_requests[0].bearer_matches(SENTINEL_KEY)
        assert all(r.headers["authorization"] == "<redacted>" for r in server.chat_requests)
        assert [e.kind for e in errors] == ["auth", "server_error", "timeout"]

    written = [p for p in tmp_path.rglob("*") if p.is_file()]
    assert cassette in written and any(p.suffix == ".json" for p in written)
    for path in written:
        assert_clean(path.read_text(encoding="utf-8", errors="replace"))
    for error in errors:
        assert_clean(str(error))
        assert_clean(repr(error))
        assert_clean(json.dumps(error.to_dict()))
        assert error.__cause__ is None and error.__context__ is None  # no client exception tagging along
    assert_clean(repr(model))
    assert_clean(repr(config) + json.dumps(config.to_dict()))
    assert_clean(json.dumps(log.to_dicts()) + json.dumps(log.totals().to_dict()))


def test_resolved_settings_hold_the_variable_name_not_the_key(tmp_path, monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", SENTINEL_KEY)
    monkeypatch.setenv("OPENAI_BASE_URL", "https://models.example.org/v1")
    settings = resolve_model_settings()
    assert settings.model.read_api_key() == SENTINEL_KEY
    for config in (settings.model, settings.detector):
        assert_clean(repr(config) + json.dumps(config.to_dict()))
    assert_clean(repr(settings))


def test_a_key_in_the_config_file_is_refused_without_repeating_it(tmp_path):
    path = tmp_path / "vilain.toml"
    path.write_text(f'[model]\nbase_url = "http://127.0.0.1:9/v1"\napi_key = "{SENTINEL_KEY}"\n')
    with pytest.raises(InputError) as caught:
        resolve_model_settings(config_file=path)
    assert "api_key_env" in str(caught.value)
    assert_clean(str(caught.value))


def test_a_server_echoing_the_key_in_a_broken_body_is_scrubbed(make_backend, make_request):
    body = f'not json, but here is your key back: {SENTINEL_KEY} and a piece {SENTINEL_KEY[:20]}'
    with FakeOpenAIServer([Malformed(body)]) as server:
        backend = make_backend(server.base_url, environ={"OPENAI_API_KEY": SENTINEL_KEY})
        with pytest.raises(ModelError) as caught:
            backend.complete(make_request())
    assert caught.value.kind == "malformed_response"
    assert_clean(str(caught.value))
