"""A small in-process cache of Fast Downward results, keyed by exactly what the planner sees.

Why: corrective rounds, the API and the benchmarks ask the planner the same question again
(same domain text, same problem text, same search and limits), and with an optimal,
deterministic search the answer is the same. Only answers that do not depend on the machine's
load are kept: solved, proved unsolvable, rejected by the translator. Time-outs, memory
exhaustion and errors are asked again. Each hit is a copy with its own lists and the time of
the call that reused it.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from dataclasses import replace

from vilain_tamp.symbolic import fd_exit_codes as fd
from vilain_tamp.symbolic.planner_result import PlannerResult

MAX_ENTRIES = 256
CACHEABLE_STATUSES = (fd.SOLVED, fd.UNSOLVABLE, fd.INVALID_INPUT)

_entries: OrderedDict[str, PlannerResult] = OrderedDict()
_lock = threading.Lock()
_stats = {"hits": 0, "misses": 0}


def key(domain_text: str, problem_text: str, search: str, time_limit_s: float, memory_limit_mb: int) -> str:
    """A digest of everything that decides the planner's answer."""
    digest = hashlib.sha256()
    for part in (domain_text, problem_text, search, repr(float(time_limit_s)), str(int(memory_limit_mb))):
        digest.update(part.encode("utf-8", "surrogatepass"))
        digest.update(b"\x00")
    return digest.hexdigest()


def get(entry_key: str | None) -> PlannerResult | None:
    """A copy of the stored result, or None."""
    if entry_key is None:
        return None
    with _lock:
        found = _entries.get(entry_key)
        if found is None:
            _stats["misses"] += 1
            return None
        _entries.move_to_end(entry_key)
        _stats["hits"] += 1
    return replace(found, steps=list(found.steps), issues=list(found.issues))


def put(entry_key: str | None, result: PlannerResult) -> None:
    """Keep a result if it is one that asking again cannot change."""
    if entry_key is None or result.status not in CACHEABLE_STATUSES or result.exit_code is None:
        return
    if result.status == fd.SOLVED and result.issues:
        return  # a plan we could not read or check cleanly is worth asking for again
    with _lock:
        _entries[entry_key] = replace(result, steps=list(result.steps), issues=list(result.issues))
        _entries.move_to_end(entry_key)
        while len(_entries) > MAX_ENTRIES:
            _entries.popitem(last=False)


def clear() -> None:
    """Forget every stored result (tests and benchmarks that time real planner calls)."""
    with _lock:
        _entries.clear()
        _stats.update(hits=0, misses=0)


def stats() -> dict[str, int]:
    """Hits, misses and entries so far in this process."""
    with _lock:
        return {**_stats, "entries": len(_entries)}
