"""What an episode asked of its models: which ones, how answers were sampled and asked, and what
the calls cost in calls, tokens and latency.

Every model-driven episode's record says so (`EpisodeRecord.model_usage`, written flat to JSON as
episode.json always had it: the names, `sampling`, `prompting`, then the call totals), because
sweeps group and price by it. Records of the rules interpreter have none.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

from vilain_tamp.models.calllog import CallTotals

__all__ = ["ModelUsage", "Prompting", "Sampling"]


@dataclass(frozen=True)
class Sampling:
    """How answers are sampled: the model's temperature and nucleus, and which sample this is."""

    temperature: float = 0.0
    top_p: float | None = None
    sample: int = 0

    def to_dict(self) -> dict[str, Any]:
        return {"temperature": self.temperature, "top_p": self.top_p, "sample": self.sample}


@dataclass(frozen=True)
class Prompting:
    """How the model is asked: the prompt style and the form its boxes are asked in."""

    prompt_style: str = "project"
    box_format: str = "normalised"

    def to_dict(self) -> dict[str, Any]:
        return {"prompt_style": self.prompt_style, "box_format": self.box_format}


@dataclass(frozen=True)
class ModelUsage:
    """The models an episode asked and what their calls came to."""

    model: str
    detector_model: str
    sampling: Sampling
    prompting: Prompting
    totals: CallTotals = field(default_factory=CallTotals)

    def to_dict(self) -> dict[str, Any]:
        return {"model": self.model, "detector_model": self.detector_model, "sampling": self.sampling.to_dict(),
                "prompting": self.prompting.to_dict(), **self.totals.to_dict()}

    @staticmethod
    def from_dict(data: Any, where: str = "model_usage") -> "ModelUsage":
        """The record `to_dict` wrote. Parts a record from before they existed lacks take their
        defaults; a part of the wrong type is a ValueError naming `where` and the part."""
        if not isinstance(data, dict):
            raise ValueError(f"'{where}' must be an object, got {type(data).__name__}")

        def need(name: str, ok: bool, expected: str) -> None:
            if not ok:
                raise ValueError(f"'{where}.{name}' must be {expected}, got {data[name]!r}")

        for name in ("model", "detector_model"):
            need(name, isinstance(data.get(name, ""), str), "a string")
        for name in ("sampling", "prompting", "by_purpose", "by_model"):
            need(name, isinstance(data.get(name, {}), dict), "an object")
        counts: dict[str, Any] = {}
        for name in _COUNTS:
            value = data.get(name, 0)
            need(name, isinstance(value, (int, float)) and not isinstance(value, bool), "a number")
            counts[name] = float(value) if name.endswith("_s") else int(value)
        sampling, prompting = data.get("sampling", {}), data.get("prompting", {})
        return ModelUsage(
            model=data.get("model", ""), detector_model=data.get("detector_model", ""),
            sampling=Sampling(float(sampling.get("temperature") or 0.0), sampling.get("top_p"), int(sampling.get("sample") or 0)),
            prompting=Prompting(str(prompting.get("prompt_style") or "project"),
                                str(prompting.get("box_format") or "normalised")),
            totals=CallTotals(**counts, by_purpose=dict(data.get("by_purpose", {})), by_model=dict(data.get("by_model", {}))))


#: the call totals that are numbers (the two `by_` tables are objects); `_s` ones are seconds
_COUNTS = tuple(f.name for f in fields(CallTotals) if not f.name.startswith("by_"))
