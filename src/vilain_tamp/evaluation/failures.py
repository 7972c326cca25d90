"""The failure mode of a finished episode, judged again from its record.

The harness classifies every record itself, from its verdict and the feedback of its last
attempt, with the pipeline's `classify_failure`, so the failure-mode figure means the same for
every record in a sweep, whichever version of the pipeline wrote it.
"""

from __future__ import annotations

from typing import Any

from vilain_tamp.pipeline.failure_modes import classify_failure


def failure_mode_of(record: dict[str, Any]) -> str | None:
    """One of FAILURE_MODES, or None for a success (an `EpisodeRecord.to_dict()` is expected)."""
    attempts = record.get("attempts") or []
    last_feedback = attempts[-1].get("feedback") if attempts else None
    return classify_failure(bool(record.get("success")), bool(record.get("plan_found")),
                            record.get("goal_reached_on_ground_truth"), last_feedback)
