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


def test_a_key_echoed_in_a_200_answer_is_redacted_before_anything_keeps_it(make_request, tmp_path, monkeypatch):
    """An endpoint or proxy that echoes the request puts the key into the answer text and the model
    name: neither the caller, the cache, the cassette, the call log nor a replay may see it."""
    from vilain_tamp.models import ReplayModel

    monkeypatch.setenv("VILAIN_TEST_KEY", SENTINEL_KEY)
    cache, cassette, log = tmp_path / "cache", tmp_path / "run.jsonl", CallLog()
    with FakeOpenAIServer([Reply('{"objects": ["knife"]}', echo_key=True)]) as server:
        config = ModelConfig(base_url=server.base_url, model="fake-vlm", api_key_env="VILAIN_TEST_KEY")
        model = build_chat_model(config, cache_dir=cache, record_to=cassette, log=log)
        fresh = model.complete(make_request("echo"))
        again = model.complete(make_request("echo"))  # from the cache
        model.close()
        assert server.chat_requests[0].bearer_matches(SENTINEL_KEY) and len(server.chat_requests) == 1
    replayed = ReplayModel(cassette).complete(make_request("echo"))
    assert fresh.text.startswith('{"objects": ["knife"]} You sent: Bearer [redacted]')
    for response in (fresh, again, replayed):
        assert_clean(response.text + response.model + json.dumps(response.to_dict()))
    for path in [p for p in tmp_path.rglob("*") if p.is_file()]:
        assert_clean(path.read_text(encoding="utf-8", errors="replace"))
    assert_clean(json.dumps(log.to_dicts()))


def test_one_redaction_step_removes_the_key_its_pieces_and_authorization_values():
    from vilain_tamp.models.redact import redact, redact_data, register_secret

    register_secret(SENTINEL_KEY)
    text = (f"key {SENTINEL_KEY} and a piece x{SENTINEL_KEY[6:26]}y\nAuthorization: Bearer other-token-1234567890\n"
            "{'authorization': 'Token abcdefghijklmnop'} and bearer qwertyuiopasdfgh")
    out = redact(text)
    assert_clean(out)
    for secret in ("other-token-1234567890", "abcdefghijklmnop", "qwertyuiopasdfgh"):
        assert secret not in out
    assert out.count("[redacted]") >= 5
    pddl = "(define (problem p) (:domain cooking) (:init (At cucumber tray) (HandEmpty a_bot)))"
    assert redact(pddl) == pddl
    nested = redact_data({"a": [f"x {SENTINEL_KEY}", 3, None], "b": {"c": (SENTINEL_KEY,)}})
    assert_clean(json.dumps(nested)) and nested["a"][1:] == [3, None]


def test_a_key_sent_over_plain_http_to_another_host_is_warned_about():
    from vilain_tamp.models.openai_compat import OpenAICompatModel

    remote = ModelConfig(base_url="http://models.example.org/v1", model="m", api_key_env="VILAIN_TEST_KEY")
    with pytest.warns(UserWarning, match="plain HTTP") as caught:
        OpenAICompatModel(remote, environ={"VILAIN_TEST_KEY": SENTINEL_KEY}).close()  # nothing is sent
    assert "models.example.org" in str(caught[0].message) and "VILAIN_TEST_KEY" in str(caught[0].message)
    assert_clean(str(caught[0].message))


@pytest.mark.parametrize("base_url", ["https://models.example.org/v1", "http://127.0.0.1:9/v1", "http://localhost:9/v1"])
def test_no_warning_over_https_or_to_loopback(base_url, recwarn):
    from vilain_tamp.models.openai_compat import OpenAICompatModel

    OpenAICompatModel(ModelConfig(base_url=base_url, model="m"), environ={"OPENAI_API_KEY": SENTINEL_KEY}).close()
    assert not [w for w in recwarn if "plain HTTP" in str(w.message)]
