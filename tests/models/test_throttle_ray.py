"""Endpoint limits across a Ray cluster: one actor per sweep holds the slots, windows and cool-downs.

The state's steps are checked alone on a fake clock; then real Ray tasks of a local cluster share
one actor: a single slot is never held by two tasks at once (also when a hold outlasts the lease,
which the holder renews), starts are spaced by the rate, a 429 cool-down set by one task holds
back another, and a task killed holding a slot frees it within a lease. The actors' "minute" is
shortened so the windows pass in a test.
"""

from __future__ import annotations

import itertools
import time

import pytest

from vilain_tamp.models.config import ModelConfig
from vilain_tamp.models.factory import endpoint_limiter
from vilain_tamp.models.throttle import EndpointLimiter, ThrottleTimeout
from vilain_tamp.models.throttle_ray import NAMESPACE, ActorPlace, LimitsState, RayEndpointLimiter, start_limits_actor

URL = "http://127.0.0.1:9/v1"
_names = itertools.count()


def test_the_state_lapses_leases_and_keeps_the_windows_on_its_own_clock() -> None:
    now = [100.0]
    state = LimitsState(minute_s=60.0, clock=lambda: now[0])
    first = state.take_slot(URL, 1, 10.0)
    assert first is not None and state.take_slot(URL, 1, 10.0) is None
    assert state.take_slot("http://127.0.0.1:8/v1", 1, 10.0) is not None  # another endpoint, its own slots
    now[0] += 8
    assert state.renew(URL, first, 10.0)  # renewed at 108: held until 118
    now[0] += 9
    assert state.take_slot(URL, 1, 10.0) is None
    now[0] += 2  # 119: the holder stopped renewing, the lease lapsed
    second = state.take_slot(URL, 1, 10.0)
    assert second is not None and not state.renew(URL, first, 10.0)
    state.release(URL, second)
    assert state.try_start(URL, 2) == 0 and state.try_start(URL, 2) == 0
    assert state.try_start(URL, 2) == pytest.approx(60.0)  # the third of the minute waits for the first to leave
    entry, wait = state.try_reserve(URL, 600, 1000)
    assert wait == 0 and entry == now[0]
    state.settle(URL, entry, 300)
    assert state.try_reserve(URL, 600, 1000)[1] == 0  # 300 + 600 fit
    assert state.try_reserve(URL, 600, 1000) == (None, pytest.approx(60.0))
    state.extend_cooldown(URL, 5.0)
    state.extend_cooldown(URL, 1.0)  # a shorter one does not cut the longer short
    assert state.cooldown_left(URL) == pytest.approx(5.0)


def test_the_factory_picks_the_actor_for_a_ray_place_and_files_otherwise(tmp_path) -> None:
    config = ModelConfig(base_url=URL, max_concurrent=2)
    place = ActorPlace(NAMESPACE, "limits-0123")
    assert ActorPlace.parse(place.text()) == place and ActorPlace.parse(str(tmp_path)) is None
    limiter = endpoint_limiter(config, place.text())
    assert isinstance(limiter, RayEndpointLimiter) and limiter.place == place and limiter.max_concurrent == 2
    assert isinstance(endpoint_limiter(config, tmp_path), EndpointLimiter)
    with pytest.raises(ValueError, match="not a limits actor"):
        ActorPlace.parse("ray-actor://no-name")


@pytest.fixture(scope="module")
def ray():
    from tests.support.ray_cluster import ray_cluster

    yield from ray_cluster(cpus=2)


_held = []  # the actors' handles: a named actor without one is collected, as the sweep's driver keeps its own


def _actor(minute_s: float = 60.0) -> ActorPlace:
    place = ActorPlace(NAMESPACE, f"limits-test-{next(_names)}")
    _held.append(start_limits_actor(place, minute_s=minute_s))
    return place


def test_two_tasks_never_hold_the_one_slot_at_once(ray) -> None:
    place = _actor()

    @ray.remote
    def holds(rounds: int, hold_s: float) -> list[tuple[float, float]]:
        limiter = RayEndpointLimiter(place, URL, max_concurrent=1, lease_s=0.4)
        held = []
        for _ in range(rounds):
            slot = limiter.acquire(30.0)
            began = time.time()
            time.sleep(hold_s)  # longer than the lease: the holder's renewals keep it
            held.append((began, time.time()))
            slot.release()
        return held

    spans = sorted(span for spans in ray.get([holds.remote(2, 0.7), holds.remote(2, 0.7)]) for span in spans)
    assert len(spans) == 4
    for (_, end), (start, _) in zip(spans, spans[1:]):
        assert start >= end - 0.01, spans


def test_the_rate_spaces_the_starts_of_every_task(ray) -> None:
    place = _actor(minute_s=0.5)  # "1 a minute" is one start per 0.5 s here

    @ray.remote
    def starts(n: int) -> list[float]:
        limiter = RayEndpointLimiter(place, URL, requests_per_minute=1)
        out = []
        for _ in range(n):
            limiter.acquire(30.0).release()
            out.append(time.time())
        return out

    times = sorted(t for group in ray.get([starts.remote(2), starts.remote(2)]) for t in group)
    gaps = [b - a for a, b in zip(times, times[1:])]
    assert len(times) == 4 and min(gaps) >= 0.45, gaps


def test_a_cool_down_set_by_one_task_holds_back_another(ray) -> None:
    place = _actor()

    @ray.remote
    def rate_limited(seconds: float) -> None:
        RayEndpointLimiter(place, URL).cool_down(seconds)

    @ray.remote
    def waits(timeout_s: float) -> float | str:
        try:
            slot = RayEndpointLimiter(place, URL).acquire(timeout_s)
        except ThrottleTimeout as error:
            return str(error)
        slot.release()
        return slot.waited_s

    ray.get(rate_limited.remote(1.5))
    assert "Retry-After" in ray.get(waits.remote(0.2))  # less time left than the cool-down
    waited = ray.get(waits.remote(10.0))
    assert 0.5 < waited < 1.6


def test_a_task_killed_holding_a_slot_frees_it_within_a_lease(ray) -> None:
    place = _actor()

    @ray.remote(max_retries=0)
    def dies_holding() -> None:
        import os

        RayEndpointLimiter(place, URL, max_concurrent=1, lease_s=1.0).acquire(5.0)
        os._exit(1)  # no release, no more renewals

    @ray.remote
    def takes() -> float:
        slot = RayEndpointLimiter(place, URL, max_concurrent=1, lease_s=1.0).acquire(10.0)
        slot.release()
        return slot.waited_s

    with pytest.raises(ray.exceptions.RayError):
        ray.get(dies_holding.remote())
    began = time.monotonic()
    waited = ray.get(takes.remote())
    assert waited < 1.5 and time.monotonic() - began < 10
