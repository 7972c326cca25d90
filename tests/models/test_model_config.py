"""Config resolution: flags > config file > environment > defaults; the detector falls back."""

from __future__ import annotations

import pytest

from vilain_tamp.errors import InputError
from vilain_tamp.models import ModelConfig, ModelError, resolve_model_settings
from vilain_tamp.models.config import LOCAL_PLACEHOLDER_KEY, load_config_file


@pytest.fixture
def config_file(tmp_path):
    def write(text: str):
        path = tmp_path / "vilain.toml"
        path.write_text(text, encoding="utf-8")
        return path

    return write


ENV = {"OPENAI_BASE_URL": "http://127.0.0.1:1111/v1"}
FILE = """
[model]
base_url = "http://127.0.0.1:2222/v1"
model = "qwen2.5-vl-7b"
timeout_s = 30

[detector]
model = "grounding-vlm"
max_retries = 1

[planner]
anything = "belongs to another layer"
"""


def test_each_field_comes_from_the_highest_source_that_sets_it(config_file):
    path = config_file(FILE)
    flags = {"base_url": "http://127.0.0.1:3333/v1", "model": None, "max_retries": 5}

    main = resolve_model_settings(flags, config_file=path, environ=ENV).model
    assert (main.base_url, main.model, main.timeout_s, main.max_retries) == (
        "http://127.0.0.1:3333/v1", "qwen2.5-vl-7b", 30.0, 5,
    )  # flag, file (the None flag does not count), file, flag
    assert resolve_model_settings(config_file=path, environ=ENV).model.base_url == "http://127.0.0.1:2222/v1"
    from_env = resolve_model_settings(environ=ENV).model
    assert from_env.base_url == ENV["OPENAI_BASE_URL"] and from_env.model == "gpt-4o"
    assert from_env.api_key_env == "OPENAI_API_KEY" and from_env.max_retries == 3


def test_no_endpoint_anywhere_says_how_to_give_one():
    with pytest.raises(InputError) as caught:
        resolve_model_settings(environ={})
    message = str(caught.value)
    assert "--base-url" in message and "[model]" in message and "OPENAI_BASE_URL" in message


def test_the_detector_falls_back_to_the_main_settings(config_file):
    settings = resolve_model_settings({"timeout_s": 12}, config_file=config_file(FILE), environ=ENV)
    detector = settings.detector
    assert detector.model == "grounding-vlm" and detector.max_retries == 1  # from [detector]
    assert detector.base_url == settings.model.base_url == "http://127.0.0.1:2222/v1"  # inherited
    assert detector.timeout_s == 12.0  # a main flag still reaches it when [detector] is silent

    flagged = resolve_model_settings(
        config_file=config_file(FILE), environ=ENV, detector_flags={"base_url": "http://127.0.0.1:4444/v1"}
    ).detector
    assert flagged.base_url == "http://127.0.0.1:4444/v1" and flagged.model == "grounding-vlm"


def test_without_detector_settings_both_are_the_same(config_file):
    settings = resolve_model_settings(environ=ENV)
    assert settings.detector == settings.model


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ('[model]\nbase_url = "http://127.0.0.1:1/v1"\ntimeout = 3\n', "unknown setting 'timeout'"),
        ('[model]\nbase_url = "http://127.0.0.1:1/v1"\nmax_retries = "3"\n', "'max_retries' has the wrong type"),
        ('[detector]\nmodel = 3\n', "[detector]"),
        ("model = 3\n", "[model] must be a table"),
        ("[model\n", "not valid TOML"),
        ('[model]\nbase_url = "ftp://127.0.0.1/v1"\n', "http(s) URL"),
        ('[model]\nbase_url = "http://127.0.0.1:1/v1"\nresponse_format = "xml"\n', "response_format must be one of"),
        ('[model]\nbase_url = "http://127.0.0.1:1/v1"\ntimeout_s = 0\n', "timeout_s must be positive"),
    ],
)
def test_bad_config_files_are_one_line_input_errors(config_file, text, says):
    path = config_file(text)
    with pytest.raises(InputError) as caught:
        resolve_model_settings(config_file=path, environ={})
    assert says in str(caught.value) and "\n" not in str(caught.value)


def test_a_missing_config_file_is_named(tmp_path):
    with pytest.raises(InputError) as caught:
        load_config_file(tmp_path / "absent.toml")
    assert "absent.toml" in str(caught.value)


def test_bad_flags_are_input_errors():
    with pytest.raises(InputError):
        resolve_model_settings({"max_retries": -1}, environ=ENV)
    with pytest.raises(InputError):
        resolve_model_settings({"base_url": "http://user:secret@127.0.0.1/v1"}, environ={})


def test_the_key_is_read_only_when_asked_and_from_the_named_variable():
    remote = ModelConfig(base_url="https://models.example.org/v1", api_key_env="VLM_KEY")
    assert remote.read_api_key({"VLM_KEY": " k-123 "}) == "k-123"
    with pytest.raises(ModelError) as caught:
        remote.read_api_key({"OPENAI_API_KEY": "not this one"})
    assert "VLM_KEY" in str(caught.value)
    for url in ("http://127.0.0.1:8000/v1", "http://localhost:11434/v1", "http://[::1]:8080/v1"):
        assert ModelConfig(base_url=url).read_api_key({}) == LOCAL_PLACEHOLDER_KEY
    assert not ModelConfig(base_url="http://10.0.0.5:8000/v1").is_local
