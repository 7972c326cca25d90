"""Assemble the model a run uses from its settings, in the one order that keeps replays complete.

    LoggingModel( RecordingModel( CachingModel( OpenAICompatModel ) ) )

Recording sits outside the cache so cassettes hold cache hits too and replay never misses on a
rerun; the log is outermost so it sees every call, answered or failed. With `replay_from` the
stack is `LoggingModel(ReplayModel)`: no client is built, no key is read, nothing goes out.

`budget` is the episode's model time; pass the same `ModelTimeBudget` to the model and the
detector of one episode. Without one, the backend makes its own from `episode_model_time_s`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Mapping

from vilain_tamp.models.base import ChatModel
from vilain_tamp.models.cache import CachingModel
from vilain_tamp.models.calllog import CallLog, LoggingModel
from vilain_tamp.models.config import ModelConfig
from vilain_tamp.models.deadline import ModelTimeBudget
from vilain_tamp.models.replay import RecordingModel, ReplayModel
from vilain_tamp.models.throttle import EndpointLimiter, Limiter, default_limits_dir
from vilain_tamp.models.throttle_ray import ActorPlace, RayEndpointLimiter


def build_chat_model(
    config: ModelConfig | None,
    *,
    cache_dir: str | Path | None = None,
    record_to: str | Path | None = None,
    replay_from: str | Path | None = None,
    log: CallLog | None = None,
    environ: Mapping[str, str] | None = None,
    sleep: Callable[[float], None] | None = None,
    budget: ModelTimeBudget | None = None,
    limits_dir: str | Path | None = None,
) -> ChatModel:
    """A ready `ChatModel`; `config` may be None only when replaying.

    With `max_concurrent`, `requests_per_minute` or `tokens_per_minute` set, every HTTP attempt waits
    for the endpoint's limits, kept in files under `limits_dir`; a sweep passes its own, so all its
    workers share them and every 429's Retry-After. A sweep on Ray passes its limits actor instead
    (`ray-actor://NAMESPACE/NAME`, see models/throttle_ray.py): files do not span machines.
    """
    model: ChatModel
    if replay_from is not None:
        model = ReplayModel(replay_from)
    else:
        if config is None:
            raise ValueError("a live model needs a ModelConfig")
        from vilain_tamp.models.openai_compat import OpenAICompatModel  # imports openai only when live

        extra: dict = {"sleep": sleep} if sleep is not None else {}
        if budget is not None:
            extra["budget"] = budget
        if config.max_concurrent or config.requests_per_minute or config.tokens_per_minute or limits_dir is not None:
            extra["limiter"] = endpoint_limiter(config, limits_dir)
        model = OpenAICompatModel(config, environ=dict(environ) if environ is not None else None, **extra)
        if cache_dir is not None:
            model = CachingModel(model, cache_dir)
        if record_to is not None:
            model = RecordingModel(model, record_to)
    if log is not None:
        model = LoggingModel(model, log)
    return model


def endpoint_limiter(config: ModelConfig, limits_dir: str | Path | None) -> Limiter:
    """The limiter of `config`'s endpoint: the sweep's Ray actor when `limits_dir` names one, else files."""
    limits: dict[str, Any] = dict(max_concurrent=config.max_concurrent, requests_per_minute=config.requests_per_minute,
                  tokens_per_minute=config.tokens_per_minute)
    place = ActorPlace.parse(str(limits_dir)) if limits_dir is not None else None
    if place is not None:
        return RayEndpointLimiter(place, config.base_url, **limits)
    return EndpointLimiter(limits_dir or default_limits_dir(), config.base_url, **limits)
