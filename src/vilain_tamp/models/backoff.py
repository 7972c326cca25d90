"""How long to wait before retrying a model call.

Exponential backoff from `backoff_initial_s`, capped at `backoff_max_s`; a server's Retry-After
(seconds, milliseconds or an HTTP date) replaces it, capped at `retry_after_cap_s` so a confused
server cannot stall a run for hours. Jitter, when asked for, is derived from the request key, so
a rerun waits exactly as long as the first run did.
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass
from email.utils import parsedate_to_datetime
from typing import Mapping


@dataclass(frozen=True)
class RetryPolicy:
    max_retries: int = 3
    initial_s: float = 1.0
    max_s: float = 30.0
    retry_after_cap_s: float = 60.0
    jitter: float = 0.0

    def delay(self, retry_number: int, retry_after: float | None = None, salt: str = "") -> float:
        """Seconds to sleep before retry `retry_number` (1 for the first retry)."""
        if retry_after is not None:
            return max(0.0, min(retry_after, self.retry_after_cap_s))
        base = min(self.max_s, self.initial_s * (2.0 ** (retry_number - 1)))
        if self.jitter > 0:
            digest = hashlib.sha256(f"{salt}:{retry_number}".encode()).digest()
            base += base * self.jitter * (int.from_bytes(digest[:4], "big") / 2**32)
        return base


def parse_retry_after(headers: Mapping[str, str] | None, now: float | None = None) -> float | None:
    """Seconds the server asked us to wait, or None when it did not say (or said nonsense)."""
    if not headers:
        return None
    lowered = {str(k).lower(): str(v) for k, v in headers.items()}
    for name, divisor in (("retry-after-ms", 1000.0), ("retry-after", 1.0)):
        raw = lowered.get(name)
        if raw is None:
            continue
        try:
            seconds = float(raw.strip()) / divisor
        except ValueError:
            seconds = None
        if seconds is not None:
            return seconds if seconds >= 0 and seconds == seconds and seconds != float("inf") else None
    raw = lowered.get("retry-after")
    if raw:
        try:
            when = parsedate_to_datetime(raw)
        except (TypeError, ValueError, IndexError):
            return None
        if when is None:
            return None
        current = time.time() if now is None else now
        return max(0.0, when.timestamp() - current)
    return None
