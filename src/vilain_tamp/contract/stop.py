"""Why corrective planning stopped before its budget: `Stop`, with its `StopKind`.

The loop of Algorithm 1 (pipeline/run.py) stops early when retrying cannot help: the interpreter
says the task is infeasible as instructed, a revision changes nothing or brings back a proposal
already tried a second time, three attempts in a row fail the same way (all `no_progress`), or
the model endpoint could not be used (`model_unavailable`, pipeline/failure_modes.py). An
episode record's `stop` is this record, written as docs/episode-record.md describes.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

__all__ = ["Stop", "StopKind"]


class StopKind(StrEnum):
    """Why the loop stopped."""

    NO_PROGRESS = "no_progress"  # retrying would not change the outcome
    INFEASIBLE = "infeasible"  # the interpreter says the task cannot be done as instructed
    MODEL_UNAVAILABLE = "model_unavailable"  # the model endpoint could not be used
    NOT_REVISED = "not_revised"  # the loop's policy does not revise this feedback (benchmark labelling)


@dataclass(frozen=True)
class Stop:
    """Why and when the loop stopped. `after_attempt` is the attempt after which it stopped (-1:
    before the first, the model being unavailable from the start). A stop of kind
    `model_unavailable` also says which request failed: the `ModelError`'s kind, its HTTP status
    and the call's purpose."""

    kind: StopKind
    message: str
    after_attempt: int
    error_kind: str | None = None
    status: int | None = None
    purpose: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", StopKind(self.kind))

    def to_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = {"kind": self.kind.value, "message": self.message}
        if self.kind is StopKind.MODEL_UNAVAILABLE:
            data.update(error_kind=self.error_kind, status=self.status, purpose=self.purpose)
        data["after_attempt"] = self.after_attempt
        return data

    @staticmethod
    def from_dict(data: dict[str, Any]) -> "Stop":
        """The record `to_dict` wrote (ValueError for a kind that is not a StopKind)."""
        return Stop(StopKind(data["kind"]), str(data.get("message", "")), int(data.get("after_attempt", -1)),
                    data.get("error_kind"), data.get("status"), data.get("purpose"))
