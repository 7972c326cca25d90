"""Fixtures for the model-backend tests: the fake OpenAI server and a backend pointed at it.

Every test runs with the OPENAI_* and proxy variables removed, so nothing can pick up a real key
or endpoint, and no proxy can sit between the client and 127.0.0.1.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest

_ROOT = Path(__file__).resolve().parents[2]
if str(_ROOT) not in sys.path:  # `pytest` (not `python -m pytest`) does not put the repo root on sys.path
    sys.path.insert(0, str(_ROOT))

from tests.support.openai_server import openai_server_fixture  # noqa: E402
from vilain_tamp.models import ModelConfig  # noqa: E402

openai_server = openai_server_fixture()


@pytest.fixture(autouse=True)
def _no_real_endpoints(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "OPENAI_ORG_ID", "OPENAI_PROJECT_ID", "OPENAI_ADMIN_KEY",
                 "HTTP_PROXY", "HTTPS_PROXY", "ALL_PROXY", "http_proxy", "https_proxy", "all_proxy"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture
def sleeps() -> list[float]:
    """Every backoff delay the backend slept (really, but tiny by config), in order."""
    return []


@pytest.fixture
def make_backend(sleeps: list[float]):
    """Build an OpenAICompatModel for a base URL with fast retries, key from `environ`."""
    from vilain_tamp.models.openai_compat import OpenAICompatModel

    built = []

    def make(base_url: str, *, environ: dict[str, str] | None = None, **overrides):
        settings = dict(model="fake-vlm", timeout_s=2.0, max_retries=2, backoff_initial_s=0.01, backoff_max_s=0.05)
        settings.update(overrides)
        config = ModelConfig(base_url=base_url, **settings)

        def sleep(seconds: float) -> None:
            sleeps.append(seconds)
            time.sleep(seconds)

        model = OpenAICompatModel(config, environ=environ if environ is not None else {}, sleep=sleep)
        built.append(model)
        return model

    yield make
    for model in built:
        model.close()


SCHEMA = {
    "type": "object",
    "properties": {"objects": {"type": "array", "items": {"type": "string"}}},
    "required": ["objects"],
    "additionalProperties": False,
}


@pytest.fixture
def answer_schema() -> dict:
    return SCHEMA


@pytest.fixture
def make_request():
    """A typical estimator request: system prompt, instruction and a scene image."""
    from tests.support.images import tiny_png
    from vilain_tamp.models import ChatMessage, ChatRequest

    def make(text: str = "List the objects on the table.", image: bytes | None = None, **overrides):
        fields = dict(model="fake-vlm", json_schema=SCHEMA, purpose="object_estimator", seed=7, max_tokens=256)
        fields.update(overrides)
        messages = [
            ChatMessage.system("You name the objects in a kitchen scene."),
            ChatMessage.user(text, image if image is not None else tiny_png()),
        ]
        return ChatRequest(messages=messages, **fields)

    return make
