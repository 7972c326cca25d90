"""Failures of the model endpoint itself, as ViLaIn meets them through the real client.

A rate limit the backend's retries absorb is invisible apart from the attempt count. A failure
that outlasts them is raised as `ModelError` (not turned into feedback: no revision can fix an
endpoint), carrying the calls made so far so the pipeline can record the episode and go on.
"""

from __future__ import annotations

import pytest

from tests.support.openai_server import Hang, rate_limited, server_error
from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
from vilain_tamp.models import ModelError


def test_a_rate_limit_then_success_is_absorbed(openai_server, make_model, observation, knowledge, answers):
    openai_server.push(rate_limited("1"), answers.boxes, answers.init, answers.goal)
    result = ViLaInInterpreter(make_model(openai_server.base_url)).initial("Slice the carrot.", observation, knowledge)
    assert result.error is None
    assert result.model_calls[0]["attempts"] == 2 and result.model_calls[0]["accepted"]
    assert len(openai_server.chat_requests) == 4


def test_server_errors_until_the_retries_run_out_raise_a_model_error(openai_server, make_model, observation, knowledge, answers):
    openai_server.push(answers.boxes, answers.init, server_error(), server_error(), server_error())
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url, max_retries=2))
    with pytest.raises(ModelError) as caught:
        interpreter.initial("Slice the carrot.", observation, knowledge)
    error = caught.value
    assert error.kind == "server_error" and error.status == 500 and error.attempts == 3
    assert error.purpose == "goal_estimator"
    calls = error.model_calls
    assert [c["purpose"] for c in calls] == ["object_estimator", "initial_state_estimator", "goal_estimator"]
    assert calls[-1]["error_kind"] == "server_error" and not calls[-1]["accepted"]
    assert error.model_time_s >= sum(c["latency_s"] for c in calls[:2])
    assert error.to_dict()["kind"] == "server_error"  # what the pipeline records


def test_a_hanging_response_hits_the_time_out(openai_server, make_model, observation, knowledge):
    openai_server.push(Hang(10))
    interpreter = ViLaInInterpreter(make_model(openai_server.base_url, timeout_s=0.3, max_retries=0))
    with pytest.raises(ModelError) as caught:
        interpreter.initial("Slice the carrot.", observation, knowledge)
    assert caught.value.kind == "timeout" and caught.value.purpose == "object_estimator"
    assert caught.value.model_calls[0]["error_kind"] == "timeout"
