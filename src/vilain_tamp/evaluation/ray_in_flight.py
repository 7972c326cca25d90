"""How many episodes a Ray sweep keeps in flight, and how often one is tried again: shared by
the fresh workers (evaluation/ray_backend.py) and the warm ones (evaluation/ray_warm.py)."""

from __future__ import annotations

import time
from typing import Any

RETRIES = 2  # an episode whose worker, node or process died runs again (same job, same seed: the same result)
CAPACITY_REFRESH_S = 30.0  # how often the number of CPUs of a joined cluster (it may grow) is asked again


class InFlight:
    """How many episodes may be in flight: `workers` when given, else `per_cpu` times the cluster's CPUs."""

    def __init__(self, workers: int | None, per_cpu: int) -> None:
        self.workers, self.per_cpu = workers, per_cpu
        self._value, self._asked = 0, float("-inf")

    def now(self, ray: Any) -> int:
        if self.workers is not None:
            return self.workers
        if time.monotonic() - self._asked > CAPACITY_REFRESH_S:
            self._value = self.per_cpu * max(1, int(ray.cluster_resources().get("CPU", 1)))
            self._asked = time.monotonic()
        return self._value
