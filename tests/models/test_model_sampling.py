"""Sampling settings and endpoint discipline: keys per sample, top_p on the wire, file-based limits.

The limits are shared through files, so two limiter objects over the same directory stand for two
worker processes (flock locks belong to open files, so they exclude each other within one process
too). The rate limit runs on a fake clock, so a minute's window costs no time.
"""

from __future__ import annotations

import json

import pytest

from vilain_tamp.errors import InputError
from vilain_tamp.models import CallLog, LoggingModel, ModelConfig, ModelError, ModelTimeBudget, ScriptedModel
from vilain_tamp.models.config import load_study_entries
from vilain_tamp.models.keys import canonical_request, request_key
from vilain_tamp.models.throttle import EndpointLimiter, ThrottleTimeout


def test_the_sample_index_and_top_p_key_answers_apart_and_leave_old_keys_alone(make_request) -> None:
    identity = {"backend": "x"}
    plain = make_request()
    assert "sample" not in canonical_request(plain, identity) and "top_p" not in canonical_request(plain, identity)
    keys = {request_key(make_request(sample=k), identity) for k in range(3)}
    assert len(keys) == 3 and request_key(plain, identity) in keys  # sample 0 is the key it always was
    assert request_key(make_request(top_p=0.9), identity) != request_key(plain, identity)
    with pytest.raises(InputError):
        make_request(top_p=0.0)
    with pytest.raises(InputError):
        make_request(sample=-1)


def test_top_p_and_temperature_go_on_the_wire_only_when_set(openai_server, make_backend, make_request) -> None:
    openai_server.push("one", "two")
    model = make_backend(openai_server.base_url)
    model.complete(make_request(temperature=0.7, top_p=0.5))
    model.complete(make_request())
    first, second = (r.body for r in openai_server.chat_requests)
    assert first["temperature"] == 0.7 and first["top_p"] == 0.5
    assert second["temperature"] == 0.0 and "top_p" not in second


def test_model_settings_check_sampling_and_read_study_entries(tmp_path) -> None:
    with pytest.raises(InputError, match="temperature"):
        ModelConfig(base_url="http://127.0.0.1:1/v1", temperature=3.0)
    with pytest.raises(InputError, match="max_concurrent"):
        ModelConfig(base_url="http://127.0.0.1:1/v1", max_concurrent=-1)
    config = tmp_path / "study.toml"
    config.write_text('[model]\nbase_url = "http://127.0.0.1:1/v1"\n\n[[models]]\nmodel = "a"\ntemperature = 0.5\n\n'
                      '[[models]]\nmodel = "b"\nbase_url = "http://127.0.0.1:2/v1"\nmax_concurrent = 2\n')
    assert load_study_entries(config) == [{"model": "a", "temperature": 0.5},
                                          {"model": "b", "base_url": "http://127.0.0.1:2/v1", "max_concurrent": 2}]
    config.write_text('[[models]]\nmodel = "a"\n[[models]]\nmodel = "a"\n')
    with pytest.raises(InputError, match="twice"):
        load_study_entries(config)


def test_a_concurrency_slot_held_by_another_worker_is_waited_for(tmp_path) -> None:
    mine = EndpointLimiter(tmp_path, "http://127.0.0.1:9/v1", max_concurrent=1)
    theirs = EndpointLimiter(tmp_path, "http://127.0.0.1:9/v1/", max_concurrent=1)  # same endpoint
    other = EndpointLimiter(tmp_path, "http://127.0.0.1:8/v1", max_concurrent=1)
    held = theirs.acquire(1.0)
    with pytest.raises(ThrottleTimeout):
        mine.acquire(0.1)
    other.acquire(0.1).release()  # another endpoint is not held up
    held.release()
    slot = mine.acquire(0.1)
    assert slot.waited_s < 0.1
    slot.release()


def fake_clock():
    """A clock at 1000 s that only a call of `sleep` moves on; `slept` lists the sleeps."""
    now = [1000.0]
    slept: list[float] = []

    def sleep(seconds: float) -> None:
        slept.append(seconds)
        now[0] += seconds

    return now, slept, sleep


def test_the_rate_limit_is_a_sliding_minute_shared_through_the_directory(tmp_path) -> None:
    now, slept, sleep = fake_clock()

    def limiter() -> EndpointLimiter:
        return EndpointLimiter(tmp_path, "http://127.0.0.1:9/v1", requests_per_minute=2, clock=lambda: now[0],
                               sleep=sleep)

    first, second = limiter(), limiter()
    first.acquire(1.0).release()
    second.acquire(1.0).release()
    assert slept == []
    with pytest.raises(ThrottleTimeout):  # the third request of the minute would start 60 s later
        first.acquire(5.0)
    first.acquire(120.0).release()
    assert sum(slept) == pytest.approx(60.0)
    stored = json.loads(next(tmp_path.glob("*.rate")).read_text())
    assert stored == [1060.0]  # the window keeps only the starts of the last minute


def test_a_call_that_cannot_get_a_slot_in_its_model_time_ends_as_a_deadline(openai_server, make_request,
                                                                             tmp_path) -> None:
    from vilain_tamp.models.openai_compat import OpenAICompatModel

    config = ModelConfig(base_url=openai_server.base_url, model="fake-vlm", max_concurrent=1)
    holder = EndpointLimiter(tmp_path, config.base_url, max_concurrent=1).acquire(1.0)
    limiter = EndpointLimiter(tmp_path, config.base_url, max_concurrent=1)
    model = OpenAICompatModel(config, environ={}, budget=ModelTimeBudget(0.2), limiter=limiter)
    try:
        with pytest.raises(ModelError) as caught:
            model.complete(make_request())
    finally:
        holder.release()
        model.close()
    assert caught.value.kind == "deadline" and openai_server.chat_requests == []


def test_the_call_log_totals_tokens_per_requested_model(make_request) -> None:
    log = CallLog()
    model = LoggingModel(ScriptedModel(lambda request: "an answer of five words"), log)
    model.complete(make_request(model="a"))
    model.complete(make_request(model="b"))
    model.complete(make_request(model="b"))
    by_model = log.totals().by_model
    assert by_model["a"]["calls"] == 1 and by_model["b"]["calls"] == 2
    assert by_model["b"]["completion_tokens"] == 10 and by_model["b"]["spent_completion_tokens"] == 10


def test_the_token_limit_reserves_an_estimate_and_keeps_what_the_answer_used(tmp_path) -> None:
    now, slept, sleep = fake_clock()

    def limiter() -> EndpointLimiter:
        return EndpointLimiter(tmp_path, "http://127.0.0.1:9/v1", tokens_per_minute=1000, clock=lambda: now[0],
                               sleep=sleep)

    first = limiter().acquire(1.0, tokens=600)
    first.settle(300)  # the answer used less than estimated: the room comes back
    first.release()
    limiter().acquire(1.0, tokens=600).release()
    assert slept == []
    with pytest.raises(ThrottleTimeout, match="1000 tokens a minute"):  # 900 used, 600 more would pass 1000
        limiter().acquire(5.0, tokens=600)
    limiter().acquire(120.0, tokens=600).release()
    assert sum(slept) == pytest.approx(60.0)  # until the first request's tokens left the window
    stored = json.loads(next(tmp_path.glob("*.tokens")).read_text())
    assert [n for _, n in stored] == [600]  # the two of the first minute have left the window


def test_a_live_call_under_a_token_limit_settles_the_servers_usage(openai_server, make_request, tmp_path) -> None:
    from vilain_tamp.models.openai_compat import OpenAICompatModel

    config = ModelConfig(base_url=openai_server.base_url, model="fake-vlm", tokens_per_minute=1_000_000)
    limiter = EndpointLimiter(tmp_path, config.base_url, tokens_per_minute=config.tokens_per_minute)
    model = OpenAICompatModel(config, environ={}, limiter=limiter)
    try:
        openai_server.push("an answer")
        response = model.complete(make_request())
    finally:
        model.close()
    ((_, used),) = json.loads(next(tmp_path.glob("*.tokens")).read_text())
    assert used == (response.usage.total_tokens or used) and used > 0


def test_each_studied_model_may_bring_its_own_detector(tmp_path) -> None:
    from vilain_tamp.evaluation.model_study import study_variants
    from vilain_tamp.pipeline.methods import MethodSettings

    config = tmp_path / "study.toml"
    config.write_text('[model]\nbase_url = "http://127.0.0.1:1/v1"\n[detector]\nmodel = "shared-vl"\n\n'
                      '[[models]]\nmodel = "a"\n\n'
                      '[[models]]\nmodel = "b"\n[models.detector]\nmodel = "b-vl"\nbase_url = "http://127.0.0.1:3/v1"\n')
    entries = load_study_entries(config)
    assert entries[1]["detector"] == {"model": "b-vl", "base_url": "http://127.0.0.1:3/v1"}
    a, b = study_variants([MethodSettings(interpreter="vilain", config_file=str(config))])
    assert (a.model_flags["model"], a.detector_flags) == ("a", {})  # the [detector] table of the file applies
    assert (b.model_flags["model"], b.detector_flags["model"]) == ("b", "b-vl") and "detector" not in b.model_flags
    config.write_text('[[models]]\nmodel = "c"\ndetector = "oops"\n')
    with pytest.raises(InputError, match="detector must be a table"):
        load_study_entries(config)


def test_a_429_is_waited_out_by_every_worker_of_the_sweep(openai_server, make_request, tmp_path) -> None:
    """One worker's 429 with Retry-After is recorded in the sweep's limits; another worker's next
    request waits for it instead of hammering the endpoint (the first retries after it, as before)."""
    from tests.support.openai_server import rate_limited
    from vilain_tamp.models.openai_compat import OpenAICompatModel

    config = ModelConfig(base_url=openai_server.base_url, model="fake-vlm", backoff_initial_s=0.01, backoff_max_s=0.01)
    slept: list[float] = []
    worker = OpenAICompatModel(config, environ={}, sleep=slept.append,
                               limiter=EndpointLimiter(tmp_path, config.base_url, sleep=slept.append))
    openai_server.push(rate_limited("2"), "after the wait")
    try:
        assert worker.complete(make_request()).text == "after the wait"
    finally:
        worker.close()
    assert slept and slept[0] == pytest.approx(2.0, abs=0.5)  # (no real time passed: the sleeps are recorded)
    waits: list[float] = []
    other = EndpointLimiter(tmp_path, config.base_url, sleep=waits.append)
    other.acquire(10.0).release()  # its request waits for what is left of the 2 s
    assert waits and 0 < waits[0] <= 2.0
