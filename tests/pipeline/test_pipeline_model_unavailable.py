"""An episode the model endpoint could not serve ends as `model_unavailable`, not as a planning failure.

The outcome is data in the record (`failure_mode` and `stop`), with the attempts made before the
outage and the time they took; the sweep summary counts these episodes apart and leaves them out
of the paper's four failure modes and the rates, and the report says how many there were. The
endpoint is a real server on 127.0.0.1 (or a closed port there).
"""

from __future__ import annotations

import pytest

from tests.pipeline.test_pipeline_with_models import BOXES, GOAL, INIT
from tests.support.openai_server import Drop, FakeOpenAIServer, closed_port
from tests.test_public_api import _episode_validator
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.result_line import ResultLine
from vilain_tamp.evaluation.summary import summarize
from vilain_tamp.pipeline.episode import EpisodeRecord
from vilain_tamp.pipeline.failure_modes import FAILURE_MODES, MODEL_UNAVAILABLE
from vilain_tamp.pipeline.methods import MethodSettings, run_with

FAST = {"model": "fake-vlm", "max_retries": 1, "backoff_initial_s": 0.01, "backoff_max_s": 0.01}


@pytest.fixture(autouse=True)
def _offline(monkeypatch):
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "HTTP_PROXY", "HTTPS_PROXY", "http_proxy", "https_proxy"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture(scope="module")
def spec():
    p = load_problem("slice_and_serve", 1)
    return p.episode_spec()


def _line(record: EpisodeRecord, problem: int = 1) -> ResultLine:
    key = EpisodeKey("slice_and_serve", problem, record.method, record.interpreter, record.max_cp, 0, 0)
    return ResultLine.from_dict(ResultLine.from_record(key, record.to_dict(), 0, f"episodes/{problem}.json").to_dict())


def test_an_unreachable_endpoint_ends_the_episode_as_model_unavailable(spec, tmp_path):
    base_url = f"http://127.0.0.1:{closed_port()}/v1"
    settings = MethodSettings(interpreter="vilain", model_flags={"base_url": base_url, **FAST}, cache_dir=None)
    record = run_with(settings, spec, max_cp=3, seed=0)

    assert not record.success and record.failure_mode == MODEL_UNAVAILABLE and MODEL_UNAVAILABLE not in FAILURE_MODES
    assert record.stop.kind == MODEL_UNAVAILABLE and record.stop.error_kind == "endpoint"
    assert record.stop.purpose == "object_estimator" and base_url in record.stop.message
    assert record.error == record.stop.message
    assert (record.time.total_s or 0.0) > 0 and record.time.model_s > 0  # the time spent is kept
    (only,) = record.attempts
    assert only.feedback.source == "model" and only.feedback.kind == MODEL_UNAVAILABLE
    assert only.model_calls and only.model_calls[-1]["error_kind"] == "endpoint"
    assert record.tp_attempts == 0 and record.mp_attempts == 0
    assert EpisodeRecord.read(record.write(tmp_path / "episode.json")).failure_mode == MODEL_UNAVAILABLE

    line = _line(record)
    assert line.failure_mode is None  # not one of the paper's four
    _assert_valid(record)


def _assert_valid(record: EpisodeRecord) -> None:
    """The record validates against the shipped episode schema, as written to episode.json."""
    _, validator = _episode_validator()
    errors = [f"{error.json_path}: {error.message}" for error in validator.iter_errors(record.to_dict())]
    assert not errors, errors


def test_an_outage_during_corrective_planning_keeps_the_attempts_before_it(spec):
    with FakeOpenAIServer() as server:
        server.push(BOXES, INIT, GOAL)  # the initial problem, whose plan fails at the motion level
        server.default = Drop()  # then the endpoint goes away for the reviser
        settings = MethodSettings(interpreter="vilain", model_flags={"base_url": server.base_url, **FAST},
                                  cache_dir=None)
        record = run_with(settings, spec, max_cp=3, seed=0)
        assert len(server.chat_requests) == 3 + 2  # the reviser's request and its one retry
    assert record.failure_mode == MODEL_UNAVAILABLE and record.stop.purpose == "reviser"
    first, last = record.attempts
    assert first.feedback.source == "motion" and first.stats.mp_attempts >= 1
    assert last.index == 1 and last.feedback.source == "model" and last.model_calls[-1]["error_kind"] == "endpoint"
    assert record.tp_attempts >= 1 and record.time.motion_planning_s > 0
    assert record.model_usage.totals.failed_calls == 1
    _assert_valid(record)

    # the summary: counted apart, left out of the rates and the paper's four failure modes
    unavailable = _line(record, 1)
    failed = EpisodeRecord.from_dict({**record.to_dict(), "failure_mode": None, "stop": None, "error": None,
                                      "attempts": [first.to_dict()]})
    lines = [unavailable, _line(failed, 2)]
    assert lines[1].failure_mode == "manipulation_planning"
    summary = summarize(lines)
    row = summary.task_rows()[0]
    assert row.n == 1 and row.model_unavailable == 1
    assert row.failure_modes["manipulation_planning"] == 1.0 and row.failure_modes["task_planning"] == 0.0
    assert row.success_rate + sum(row.failure_modes.values()) == pytest.approx(1.0)
    overall = summary.overall_rows()[0]
    assert overall.model_unavailable == 1 and overall.n == 1
    assert summary.to_dict()["rows"][0]["model_unavailable"] == 1

    from pathlib import Path

    from vilain_tamp.evaluation.report import render_report

    figures = {name: Path(f"{name}.png") for name in ("success", "failure_modes", "cp")}
    text = render_report(summary, figures)
    assert "model_unavailable" in text and "1 episode" in text


def test_a_row_of_only_unavailable_episodes_has_no_rates(spec):
    base_url = f"http://127.0.0.1:{closed_port()}/v1"
    settings = MethodSettings(interpreter="vilain", model_flags={"base_url": base_url, **FAST, "max_retries": 0},
                              cache_dir=None)
    record = run_with(settings, spec, max_cp=0, seed=0)
    summary = summarize([_line(record)])
    row = summary.task_rows()[0]
    assert (row.n, row.model_unavailable, row.success_rate) == (0, 1, 0.0)
    assert sum(row.failure_modes.values()) == 0.0
    assert summary.overall_rows()[0].task_mean_success_rate is None


def test_the_model_timeout_option_reaches_the_model_settings():
    from vilain_tamp.cli import build_parser
    from vilain_tamp.cli.episode_commands import method_settings
    from vilain_tamp.models.config import resolve_model_settings

    for argv in (["run", "--task", "pick_and_place", "--problem", "1", "--model-timeout", "45"],
                 ["eval", "--out", "x", "--model-timeout", "45"]):
        args = build_parser().parse_args(argv)
        settings = method_settings(args, interpreter="vilain", method="vilain-tamp")
        assert settings.model_flags["episode_model_time_s"] == 45.0
        resolved = resolve_model_settings({**settings.model_flags, "base_url": "http://127.0.0.1:1/v1"})
        assert resolved.model.episode_model_time_s == 45.0
