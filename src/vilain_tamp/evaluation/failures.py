"""The failure mode of a finished episode, judged again from its record.

The harness classifies every record itself, from its verdict and the feedback of its last
attempt, with the pipeline's `failure_mode` (what `classify_failure` judges by), so the failure-mode figure means the same for
every record in a sweep, whichever version of the pipeline wrote it.
"""

from __future__ import annotations

from typing import Any

from vilain_tamp.pipeline.failure_modes import failure_mode


def failure_mode_of(record: dict[str, Any]) -> str | None:
    """One of FAILURE_MODES, or None for a success (an `EpisodeRecord.to_dict()` is expected)."""
    attempts = record.get("attempts") or []
    last = attempts[-1].get("feedback") if attempts else None
    last = last if isinstance(last, dict) else {}
    return failure_mode(bool(record.get("success")), bool(record.get("plan_found")),
                        record.get("goal_reached_on_ground_truth"), last.get("source"), last.get("kind"))
