"""Endpoint discipline shared by every process of a sweep: at most N requests in flight, at most R a
minute, at most K tokens a minute.

A sweep runs each episode in its own process, so an in-memory semaphore cannot bound what an
endpoint sees. `Limiter` is how a request waits (the deadlines, the messages); where the state
lives is a subclass's business: `EndpointLimiter` keeps it in files (POSIX `flock`, released by
the kernel when a process dies, so a killed worker never leaks a slot) for the processes of one
machine; `throttle_ray.RayEndpointLimiter` keeps it in a Ray actor for a cluster. Concurrency: one
lock file per slot, a request holds one while it is in flight. Rate: a sliding-window log of
request start times in one JSON file, read and rewritten under its lock; a request starts only
when fewer than the window's capacity started in the last window. Tokens: a log of (start,
tokens) in one file; a request reserves its estimated tokens when it starts (it waits while the
last minute's tokens and its own would pass the limit) and settles the entry with the tokens the
answer reports. The window steps are pure functions (`_started`, `_reserved`, `_settled`) that
both stores apply. All are keyed by the endpoint's URL, so workers calling two endpoints do not
throttle each other. A 429 with Retry-After is shared too: `cool_down(s)` records until when the
endpoint asked to be left alone, and every worker's next request waits for it. Waiting is bounded
by the caller's time left (the episode's model time): a request that cannot start in time raises
`ThrottleTimeout`.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable, TypeVar

if TYPE_CHECKING:
    from vilain_tamp.models.base import ChatRequest

try:  # POSIX
    import fcntl
except ImportError:  # pragma: no cover - not on Windows
    fcntl = None  # type: ignore[assignment]  # not POSIX: no file locks, so no limits shared across processes

POLL_S = 0.02  # how often a waiting request looks for a free slot
WINDOW_S = 60.0
_Result = TypeVar("_Result")


class ThrottleTimeout(Exception):
    """No slot or rate token within the time the caller had left."""


class Slot:
    """A held concurrency slot (or none, when concurrency is unlimited); release exactly once.
    `settle(tokens)` replaces the request's reserved token estimate by what it really used."""

    def __init__(self, release: Callable[[], None] | None, waited_s: float,
                 settle: Callable[[int], None] | None = None) -> None:
        self._release = release
        self.waited_s = waited_s
        self._settle = settle

    def settle(self, tokens: int) -> None:
        if self._settle is not None:
            self._settle(int(tokens))
            self._settle = None

    def release(self) -> None:
        if self._release is not None:
            self._release()
            self._release = None


@dataclass(frozen=True)
class Limits:
    """One endpoint's limits (0: none). A rate below one a minute is one request per 60/rate
    seconds: capacity 1 and a longer window."""

    max_concurrent: int = 0
    requests_per_minute: float = 0.0
    tokens_per_minute: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.max_concurrent, bool) or not isinstance(self.max_concurrent, int) or self.max_concurrent < 0:
            raise ValueError(f"max_concurrent must be a non-negative integer, got {self.max_concurrent!r}")
        for name in ("requests_per_minute", "tokens_per_minute"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
                raise ValueError(f"{name} must be a non-negative number, got {value!r}")

    @property
    def capacity(self) -> int:
        """Requests the sliding window admits."""
        rate = self.requests_per_minute
        return max(1, math.floor(rate)) if rate else 0

    def window(self, minute_s: float = WINDOW_S) -> float:
        """The sliding window's length (a minute, or longer for rates below one a minute)."""
        rate = self.requests_per_minute
        return minute_s * self.capacity / rate if rate else 0.0


class Limiter:
    """How a request waits for its endpoint's limits, whatever holds their state.

    Subclasses keep the state (files for the processes of one machine, a Ray actor for a cluster)
    and implement the five atomic steps below; the waiting, the deadlines and the messages are
    here, once. Every step answers at once: "done", or how long until it may be.
    """

    poll_s = POLL_S  # how often a request waiting for a concurrency slot looks again

    def __init__(self, endpoint: str, limits: Limits, sleep: Callable[[float], None] = time.sleep) -> None:
        self.endpoint = endpoint.rstrip("/")
        self.limits = limits
        self.max_concurrent = limits.max_concurrent
        self.requests_per_minute = float(limits.requests_per_minute)
        self.tokens_per_minute = float(limits.tokens_per_minute)
        self.capacity = limits.capacity
        self.window_s = limits.window()
        self._sleep = sleep

    def __repr__(self) -> str:
        return (f"{type(self).__name__}({self.endpoint!r}, max_concurrent={self.max_concurrent}, "
                f"requests_per_minute={self.requests_per_minute:g})")

    @property
    def active(self) -> bool:
        """Whether the limits are enforced here (a limiter made for a sweep always shares its cool-downs)."""
        return True

    # -- the atomic steps a store implements ------------------------------------------------------
    def _cooldown_left(self) -> float:
        """Seconds until the endpoint's last Retry-After is over (0 or less: it is)."""
        raise NotImplementedError

    def _extend_cooldown(self, seconds: float) -> None:
        """No request starts in the next `seconds` (a longer cool-down already set stays)."""
        raise NotImplementedError

    def _try_slot(self) -> Callable[[], None] | None:
        """Take a free concurrency slot (returning what releases it), or None when all are held."""
        raise NotImplementedError

    def _try_start(self) -> float:
        """Log a request start now (0) or say how long until the window admits one."""
        raise NotImplementedError

    def _try_reserve(self, tokens: int) -> tuple[float | None, float]:
        """Reserve `tokens` now: (the entry, 0), or (None, how long until they fit)."""
        raise NotImplementedError

    def _settle_tokens(self, entry: float, used: int) -> None:
        """The reservation made at `entry` holds the tokens really used."""
        raise NotImplementedError

    # -- the waiting ------------------------------------------------------------------------------
    def cool_down(self, seconds: float) -> None:
        """The endpoint answered 429 with Retry-After `seconds`: no worker starts a request before then."""
        if not self.active or not seconds or seconds <= 0:
            return
        self._extend_cooldown(float(seconds))

    def acquire(self, timeout_s: float, tokens: int = 0) -> Slot:
        """Wait for a concurrency slot, a rate token and room for `tokens` (the request's estimate)
        in the minute's token budget; raises ThrottleTimeout past `timeout_s`."""
        started = time.monotonic()
        if not self.active:
            return Slot(None, 0.0)
        self._cooled(started, timeout_s)
        release = self._slot(started, timeout_s) if self.max_concurrent else None
        settle = None
        try:
            if self.requests_per_minute:
                self._token(started, timeout_s)
            if self.tokens_per_minute:
                settle = self._reserve(started, timeout_s, max(0, int(tokens)))
        except BaseException:
            Slot(release, 0.0).release()
            raise
        return Slot(release, time.monotonic() - started, settle)

    def _left(self, started: float, timeout_s: float) -> float:
        return timeout_s - (time.monotonic() - started)

    def _cooled(self, started: float, timeout_s: float) -> None:
        wait = self._cooldown_left()
        if wait <= 0:
            return
        if wait >= self._left(started, timeout_s):
            raise ThrottleTimeout(f"{self.endpoint} asked (429, Retry-After) to be left alone for {wait:.1f} s more, "
                                  "longer than the time left")
        self._sleep(wait)

    def _slot(self, started: float, timeout_s: float) -> Callable[[], None]:
        while True:
            release = self._try_slot()
            if release is not None:
                return release
            if self._left(started, timeout_s) <= self.poll_s:
                raise ThrottleTimeout(f"all {self.max_concurrent} request slots of {self.endpoint} stayed busy")
            self._sleep(self.poll_s)

    def _token(self, started: float, timeout_s: float) -> None:
        while True:
            wait = self._try_start()
            if wait <= 0:
                return
            if wait >= self._left(started, timeout_s):
                raise ThrottleTimeout(f"{self.endpoint} allows {self.requests_per_minute:g} requests a minute; "
                                      f"the next may start in {wait:.1f} s, later than the time left")
            self._sleep(min(wait, 1.0))

    def _reserve(self, started: float, timeout_s: float, tokens: int) -> Callable[[int], None]:
        """Wait until the last minute's tokens and `tokens` fit the limit, then log them; returns
        the function that settles the entry with the tokens really used."""
        while True:
            entry, wait = self._try_reserve(tokens)
            if entry is not None:
                return lambda used: self._settle_tokens(entry, used)
            if wait >= self._left(started, timeout_s):
                raise ThrottleTimeout(f"{self.endpoint} allows {self.tokens_per_minute:g} tokens a minute; "
                                      f"room for {tokens} more comes in {wait:.1f} s, later than the time left")
            self._sleep(min(wait, 1.0))


class EndpointLimiter(Limiter):
    """Limits for one endpoint, enforced across the processes of one machine through files under `directory`."""

    def __init__(self, directory: str | Path, endpoint: str, *, max_concurrent: int = 0,
                 requests_per_minute: float = 0.0, tokens_per_minute: float = 0.0,
                 clock: Callable[[], float] = time.time,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        super().__init__(endpoint, Limits(max_concurrent, requests_per_minute, tokens_per_minute), sleep)
        self.directory = Path(directory)
        self._stem = hashlib.sha256(self.endpoint.encode("utf-8")).hexdigest()[:16]
        self._clock = clock

    @property
    def active(self) -> bool:
        return fcntl is not None

    def acquire(self, timeout_s: float, tokens: int = 0) -> Slot:
        if self.active:
            self.directory.mkdir(parents=True, exist_ok=True)
        return super().acquire(timeout_s, tokens)

    def _path(self, suffix: str) -> Path:
        return self.directory / f"{self._stem}.{suffix}"

    def _cooldown_left(self) -> float:
        try:
            until = float(self._path("cooldown").read_text(encoding="utf-8") or 0)
        except (OSError, ValueError):
            return 0.0
        return until - self._clock()

    def _extend_cooldown(self, seconds: float) -> None:
        self.directory.mkdir(parents=True, exist_ok=True)
        until = self._clock() + seconds
        self._update(self._path("cooldown"), lambda text: (None, repr(max(until, _number(text)))))

    def _try_slot(self) -> Callable[[], None] | None:
        for index in range(self.max_concurrent):
            fd = os.open(self._path(f"slot{index}"), os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                continue
            return lambda: os.close(fd)  # closing drops the flock
        return None

    def _try_start(self) -> float:
        def change(text: str) -> tuple[float, str | None]:
            new, wait = _started(_numbers(text), self._clock(), self.capacity, self.window_s)
            return wait, None if new is None else json.dumps(new)

        return self._update(self._path("rate"), change)

    def _try_reserve(self, tokens: int) -> tuple[float | None, float]:
        return self._tokens(lambda log, now: _reserved(log, now, tokens, self.tokens_per_minute))

    def _settle_tokens(self, entry: float, used: int) -> None:
        self._tokens(lambda log, now: _settled(log, entry, used))

    def _tokens(self, change: Callable[[list, float], tuple]) -> tuple:
        """Apply `change(log, now) -> (new log or None, result, wait)` to the token log; returns (result, wait)."""
        def step(text: str) -> tuple[tuple, str | None]:
            now = self._clock()
            new, result, wait = change(_in_window(_token_log(text), now), now)
            return (result, wait), None if new is None else json.dumps(new)

        return self._update(self._path("tokens"), step)

    def _update(self, path: Path, change: Callable[[str], tuple[_Result, str | None]]) -> _Result:
        """Read `path`, apply `change(text) -> (result, new text or None)` and write it back, all
        under the file's lock (a torn or foreign file reads as empty)."""
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            with os.fdopen(os.dup(fd), "r+", encoding="utf-8") as handle:
                result, text = change(handle.read())
                if text is not None:
                    handle.seek(0)
                    handle.truncate()
                    handle.write(text)
                    handle.flush()
                return result
        finally:
            os.close(fd)


def _number(text: str) -> float:
    try:
        return float(text or 0)
    except ValueError:
        return 0.0


def _numbers(text: str) -> list[float]:
    try:
        return [float(t) for t in json.loads(text or "[]")]
    except (ValueError, TypeError):
        return []  # a torn or foreign file: start a fresh window


def _token_log(text: str) -> list:
    try:
        return [[float(t), int(n)] for t, n in json.loads(text or "[]")]
    except (ValueError, TypeError):
        return []  # a torn or foreign file: start a fresh window


def _started(starts: list[float], now: float, capacity: int, window_s: float) -> tuple[list[float] | None, float]:
    """The sliding window of request starts: (the window with a start now, 0) when it has room,
    else (None, how long until its oldest counted start leaves it)."""
    starts = sorted(t for t in starts if now - t < window_s)
    if len(starts) >= capacity:
        return None, starts[len(starts) - capacity] + window_s - now
    return starts + [now], 0.0


def _in_window(log: list, now: float, window_s: float = WINDOW_S) -> list:
    """The token log's entries of the last minute."""
    return [entry for entry in log if now - entry[0] < window_s]


def _reserved(log: list, now: float, tokens: int, limit: float, window_s: float = WINDOW_S) -> tuple:
    """Log `tokens` now if they fit the minute's limit (a request larger than the whole limit goes
    alone, once the window is empty); else how long until enough of the window expires."""
    used = sum(n for _, n in log)
    if used + tokens <= limit or not log:
        return log + [[now, tokens]], now, 0.0
    freed, wait = 0, 0.0
    for start, n in sorted(log):
        freed += n
        wait = start + window_s - now
        if used - freed + tokens <= limit:
            break
    return None, None, max(wait, POLL_S)


def _settled(log: list, entry: float, used: int) -> tuple:
    """The reservation made at `entry` holds the tokens really used now."""
    return [[t, used] if t == entry else [t, n] for t, n in log], None, 0.0


#: an image part is counted as this many tokens in an estimate (a 1280x720 image in "auto" detail
#: is of this order for OpenAI's vision models; the answer's usage replaces the estimate)
IMAGE_TOKENS = 800


def estimated_tokens(request: ChatRequest) -> int:
    """A request's tokens before it is sent: its text at about 4 characters a token, each image as
    IMAGE_TOKENS, and the answer's max_tokens when set (else as much again as the prompt)."""
    text = sum(len(part.text) for message in request.messages for part in message.parts if hasattr(part, "text"))
    images = sum(1 for message in request.messages for part in message.parts if not hasattr(part, "text"))
    prompt = text // 4 + IMAGE_TOKENS * images
    max_tokens = getattr(request, "max_tokens", None)
    answer = max_tokens if max_tokens else max(256, prompt // 4)
    return int(prompt + answer)


def default_limits_dir() -> Path:
    """Where the limit files of runs outside a sweep go (one machine, one user)."""
    import tempfile

    return Path(tempfile.gettempdir()) / f"vilain-tamp-limits-{os.getuid() if hasattr(os, 'getuid') else 'user'}"
