"""Endpoint limits shared by every worker of a sweep on a Ray cluster, held by one named actor.

The file limits of `throttle.EndpointLimiter` bind the processes of one machine only; a sweep on
several machines keeps the same state in one Ray actor instead (`LimitsState`, one per sweep,
named by the driver and found by name by the workers). The actor runs the same window steps
(`_started`, `_reserved`, `_settled`) on its own monotonic clock, so the machines' clocks never
have to agree, and each call is atomic because the actor runs one call at a time. What a request
waits for and how long is `throttle.Limiter`'s, as for the files.

A concurrency slot is a lease: it lapses `lease_s` after it was taken or last renewed, and the
process holding it renews it from a thread while the request is in flight. A worker killed
mid-request (a node lost, a cancelled task) stops renewing, so its slot frees itself within a
lease instead of starving the sweep.

Where the limits live travels with the job as text, `ray-actor://NAMESPACE/NAME`, in the
settings' `limits_dir` (models/factory.py picks this limiter for it): a name, never a key.
"""

from __future__ import annotations

import itertools
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable

from vilain_tamp.models.throttle import WINDOW_S, Limiter, Limits, _in_window, _reserved, _settled, _started

PREFIX = "ray-actor://"
NAMESPACE = "vilain-tamp"
LEASE_S = 30.0  # a slot whose holder stopped renewing frees itself after this
RAY_POLL_S = 0.1  # a waiting request asks the actor for a slot this often (one round trip each)


@dataclass(frozen=True)
class ActorPlace:
    """The named actor holding a sweep's limits."""

    namespace: str
    name: str

    def text(self) -> str:
        """The form that goes in `MethodSettings.limits_dir`."""
        return f"{PREFIX}{self.namespace}/{self.name}"

    @staticmethod
    def parse(text: str | None) -> "ActorPlace | None":
        """The place `text` names, or None when it is a directory (or nothing)."""
        if not text or not str(text).startswith(PREFIX):
            return None
        namespace, _, name = str(text)[len(PREFIX):].partition("/")
        if not namespace or not name:
            raise ValueError(f"not a limits actor: {text!r} (expected {PREFIX}NAMESPACE/NAME)")
        return ActorPlace(namespace, name)


class LimitsState:
    """The limits' state of every endpoint of one sweep (the body of the Ray actor; plain Python).

    `minute_s` is the rate windows' minute (60 s; tests shorten it)."""

    def __init__(self, minute_s: float = WINDOW_S, clock: Callable[[], float] = time.monotonic) -> None:
        self.minute_s = float(minute_s)
        self._clock = clock
        self._cooldown: dict[str, float] = {}  # endpoint -> until
        self._leases: dict[str, dict[int, float]] = {}  # endpoint -> {lease: expires}
        self._starts: dict[str, list[float]] = {}
        self._tokens: dict[str, list] = {}
        self._ids = itertools.count(1)

    def ping(self) -> bool:
        return True

    def cooldown_left(self, endpoint: str) -> float:
        return self._cooldown.get(endpoint, 0.0) - self._clock()

    def extend_cooldown(self, endpoint: str, seconds: float) -> None:
        until = self._clock() + float(seconds)
        self._cooldown[endpoint] = max(until, self._cooldown.get(endpoint, 0.0))

    def take_slot(self, endpoint: str, max_concurrent: int, lease_s: float) -> int | None:
        now = self._clock()
        leases = {k: t for k, t in self._leases.get(endpoint, {}).items() if t > now}  # lapsed ones free
        self._leases[endpoint] = leases
        if len(leases) >= max_concurrent:
            return None
        lease = next(self._ids)
        leases[lease] = now + float(lease_s)
        return lease

    def renew(self, endpoint: str, lease: int, lease_s: float) -> bool:
        """Extend a lease still held; False when it lapsed (its slot may be someone else's now)."""
        leases = self._leases.get(endpoint, {})
        now = self._clock()
        if leases.get(lease, 0.0) <= now:
            leases.pop(lease, None)
            return False
        leases[lease] = now + float(lease_s)
        return True

    def release(self, endpoint: str, lease: int) -> None:
        self._leases.get(endpoint, {}).pop(lease, None)

    def try_start(self, endpoint: str, requests_per_minute: float) -> float:
        limits = Limits(requests_per_minute=requests_per_minute)
        new, wait = _started(self._starts.get(endpoint, []), self._clock(), limits.capacity,
                             limits.window(self.minute_s))
        if new is not None:
            self._starts[endpoint] = new
        return wait

    def try_reserve(self, endpoint: str, tokens: int, tokens_per_minute: float) -> tuple[float | None, float]:
        now = self._clock()
        log = _in_window(self._tokens.get(endpoint, []), now, self.minute_s)
        new, entry, wait = _reserved(log, now, int(tokens), float(tokens_per_minute), self.minute_s)
        self._tokens[endpoint] = log if new is None else new
        return entry, wait

    def settle(self, endpoint: str, entry: float, used: int) -> None:
        self._tokens[endpoint] = _settled(self._tokens.get(endpoint, []), entry, int(used))[0]


def start_limits_actor(place: ActorPlace, minute_s: float = WINDOW_S) -> Any:
    """Create the sweep's limits actor (the driver calls this once, connected to the cluster).

    It is owned by the driver, so it ends with it; keep the handle returned for the sweep's length
    (Ray collects a named actor nobody holds). One left by a driver that was killed is replaced:
    the caller holds the sweep's lock, so no live sweep can be using that name."""
    import ray

    try:
        ray.kill(ray.get_actor(place.name, namespace=place.namespace))
    except ValueError:  # none of that name: the usual case
        pass
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    # on the driver's node: the sweep ends with that node anyway, so no other node's loss resets the limits
    here = NodeAffinitySchedulingStrategy(ray.get_runtime_context().get_node_id(), soft=True)
    actor_class = ray.remote(  # type: ignore[call-overload]  # ray's stubs omit NodeAffinitySchedulingStrategy
        num_cpus=0, max_restarts=0, scheduling_strategy=here)(LimitsState)
    for _ in range(50):  # a killed actor's name is freed shortly after
        try:
            actor = actor_class.options(name=place.name, namespace=place.namespace).remote(minute_s)
            break
        except ValueError:
            time.sleep(0.1)
    else:
        raise RuntimeError(f"the limits actor name {place.name!r} stays taken in namespace {place.namespace!r}")
    ray.get(actor.ping.remote())
    return actor


class _Lease:
    """A held slot, renewed from a daemon thread until released."""

    def __init__(self, actor: Any, endpoint: str, lease: int, lease_s: float) -> None:
        self._actor, self._endpoint, self._lease, self._lease_s = actor, endpoint, lease, lease_s
        self._done = threading.Event()
        threading.Thread(target=self._renew, name="vilain-tamp-slot-lease", daemon=True).start()

    def _renew(self) -> None:
        import ray

        while not self._done.wait(self._lease_s / 3):
            try:
                if not ray.get(self._actor.renew.remote(self._endpoint, self._lease, self._lease_s)):
                    return
            except Exception:  # noqa: BLE001 - the actor is gone (the sweep ended): nothing to renew
                return

    def release(self) -> None:
        import ray

        self._done.set()
        try:
            ray.get(self._actor.release.remote(self._endpoint, self._lease))
        except Exception:  # noqa: BLE001 - the actor is gone; the lease lapses with it
            pass


class RayEndpointLimiter(Limiter):
    """Limits for one endpoint, enforced across a Ray cluster by the sweep's limits actor."""

    poll_s = RAY_POLL_S

    def __init__(self, place: ActorPlace | str, endpoint: str, *, max_concurrent: int = 0,
                 requests_per_minute: float = 0.0, tokens_per_minute: float = 0.0, lease_s: float = LEASE_S,
                 sleep: Callable[[float], None] = time.sleep) -> None:
        super().__init__(endpoint, Limits(max_concurrent, requests_per_minute, tokens_per_minute), sleep)
        parsed = ActorPlace.parse(place) if isinstance(place, str) else place
        if parsed is None:
            raise ValueError(f"not a limits actor: {place!r}")
        self.place = parsed
        self.lease_s = float(lease_s)
        self._handle: Any = None

    def _actor(self) -> Any:
        if self._handle is None:
            import ray

            try:
                self._handle = ray.get_actor(self.place.name, namespace=self.place.namespace)
            except ValueError:
                raise RuntimeError(f"the sweep's limits actor {self.place.text()} is gone (its driver ended?)") from None
        return self._handle

    def _call(self, method: str, *args: Any) -> Any:
        import ray

        return ray.get(getattr(self._actor(), method).remote(self.endpoint, *args))

    def _cooldown_left(self) -> float:
        return self._call("cooldown_left")

    def _extend_cooldown(self, seconds: float) -> None:
        self._call("extend_cooldown", seconds)

    def _try_slot(self) -> Callable[[], None] | None:
        lease = self._call("take_slot", self.max_concurrent, self.lease_s)
        return None if lease is None else _Lease(self._actor(), self.endpoint, lease, self.lease_s).release

    def _try_start(self) -> float:
        return self._call("try_start", self.requests_per_minute)

    def _try_reserve(self, tokens: int) -> tuple[float | None, float]:
        return tuple(self._call("try_reserve", tokens, self.tokens_per_minute))

    def _settle_tokens(self, entry: float, used: int) -> None:
        self._call("settle", entry, used)
