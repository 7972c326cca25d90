"""The model usage an episode record keeps (pipeline/model_usage.py): written flat as episode.json
always had it, read back whole, and a malformed part refused by name."""

import json

import pytest

from vilain_tamp.models.calllog import CallTotals
from vilain_tamp.pipeline.model_usage import ModelUsage, Prompting, Sampling


def test_usage_round_trips_through_the_flat_json_episode_records_have_always_had():
    usage = ModelUsage("gpt-4o", "qwen2.5-vl", Sampling(0.7, 0.9, 2), Prompting("authors", "qwen"),
                       CallTotals(calls=5, failed_calls=1, prompt_tokens=900, latency_s=3.5, by_purpose={"goal": 2},
                                  by_model={"gpt-4o": {"calls": 5}}))
    data = json.loads(json.dumps(usage.to_dict()))
    assert data["calls"] == 5 and data["sampling"] == {"temperature": 0.7, "top_p": 0.9, "sample": 2}
    assert data["prompting"] == {"prompt_style": "authors", "box_format": "qwen"}
    assert ModelUsage.from_dict(data) == usage


def test_a_record_from_before_spent_tokens_and_prompting_reads_with_their_defaults():
    old = {"model": "gpt-4o", "detector_model": "gpt-4o", "sampling": {"temperature": 0.0, "top_p": None, "sample": 0},
           "calls": 3, "prompt_tokens": 10, "completion_tokens": 4, "latency_s": 1.0}
    usage = ModelUsage.from_dict(old)
    assert usage.prompting == Prompting("project", "normalised") and usage.totals.spent_prompt_tokens == 0
    assert usage.totals.calls == 3 and usage.totals.by_model == {}


@pytest.mark.parametrize("part, value, expected", [
    ("calls", "many", "'model_usage.calls' must be a number, got 'many'"),
    ("sampling", [0.7], "'model_usage.sampling' must be an object, got [0.7]"),
    ("model", 4, "'model_usage.model' must be a string, got 4"),
    ("latency_s", True, "'model_usage.latency_s' must be a number, got True"),
])
def test_a_malformed_part_is_refused_by_name(part, value, expected):
    with pytest.raises(ValueError) as error:
        ModelUsage.from_dict({"model": "m", part: value})
    assert str(error.value) == expected
