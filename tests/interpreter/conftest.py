"""Fixtures for the interpreter tests: the fake OpenAI server, models built on it, scripted answers.

Models are built exactly as a run builds them (`build_chat_model` with the real `openai` client)
and pointed at a scripted server on 127.0.0.1; OPENAI_* and proxy variables are removed so
nothing can reach a real endpoint. Backoff and Retry-After are capped at milliseconds.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

_ROOT = Path(__file__).resolve().parents[2]
if str(_ROOT) not in sys.path:
    sys.path.insert(0, str(_ROOT))

from tests.support.images import tiny_png  # noqa: E402
from tests.support.openai_server import openai_server_fixture  # noqa: E402
from vilain_tamp.models import ModelConfig, build_chat_model  # noqa: E402
from vilain_tamp.perception.observation import Observation  # noqa: E402
from vilain_tamp.symbolic import load_domain, load_knowledge  # noqa: E402

openai_server = openai_server_fixture()


@pytest.fixture(autouse=True)
def _no_real_endpoints(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "OPENAI_ORG_ID", "OPENAI_PROJECT_ID", "OPENAI_ADMIN_KEY",
                 "HTTP_PROXY", "HTTPS_PROXY", "ALL_PROXY", "http_proxy", "https_proxy", "all_proxy"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture(scope="session")
def domain():
    return load_domain()


@pytest.fixture(scope="session")
def knowledge():
    return load_knowledge()


@pytest.fixture
def image() -> bytes:
    return tiny_png((120, 160, 90), (8, 6))


@pytest.fixture
def observation(image: bytes) -> Observation:
    return Observation(image_png=image)


@pytest.fixture
def make_model():
    """A ChatModel on a base URL, built by `build_chat_model`, with fast retries."""
    built = []

    def make(base_url: str, *, record_to=None, **overrides):
        settings = dict(model="fake-vlm", timeout_s=5.0, max_retries=2, backoff_initial_s=0.001,
                        backoff_max_s=0.01, retry_after_cap_s=0.01)
        settings.update(overrides)
        model = build_chat_model(ModelConfig(base_url=base_url, **settings), record_to=record_to, environ={})
        built.append(model)
        return model

    yield make
    for model in built:
        model.close()


def _boxes_json(*entries: tuple[str, list[float]]) -> str:
    return json.dumps({"objects": [{"label": label, "box": box} for label, box in entries]})


@pytest.fixture
def boxes_json():
    """Build a detector answer from (label, box) pairs."""
    return _boxes_json


INIT = """(:init
    (HandEmpty a_bot)
    (HandEmpty b_bot)
    (At carrot tray)
    (isNotFree tray)
    (At knife knife_holder)
    (isNotFree knife_holder)
    (ToolHolder knife_holder)
    (isWorkspace cutting_board)
)"""


@pytest.fixture
def answers() -> SimpleNamespace:
    """Answers of a good Slice Food episode (carrot on the tray, two plates, the knife in its holder)."""
    return SimpleNamespace(
        boxes=_boxes_json(
            ("carrot", [0.40, 0.30, 0.55, 0.42]),
            ("plate", [0.70, 0.60, 0.85, 0.80]),
            ("carrot", [0.41, 0.30, 0.56, 0.43]),  # the same carrot again: IoU ~0.87
            ("plate", [0.10, 0.60, 0.25, 0.80]),
            ("knife", [0.05, 0.05, 0.15, 0.30]),
        ),
        init="```pddl\n" + INIT + "\n```",
        init_plain=INIT,
        goal="(:goal (and (isSliced carrot)))",
    )
