"""A model study through `vilain-tamp eval`: two model names at one endpoint, three sampled answers each.

The endpoint is the real loopback chat-completions server; it answers every request with text
that names the model, seed and temperature it was asked with, so independent samples are visibly
different answers. The answers are not usable boxes, so each episode ends after the object
estimator's retries (a failure, recorded as data): the test is about the model axis, sampling,
the cache, tokens and cost, not about planning.
"""

from __future__ import annotations

import json
from pathlib import Path

from tests.evaluation.conftest import run_eval
from tests.support.openai_server import FakeOpenAIServer, RecordedRequest, Reply
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.pipeline.methods import MethodSettings, run_with

PRICES = {"a": {"input": 1.0, "output": 2.0}, "b": {"input": 10.0, "output": 20.0}}


def _answer(request: RecordedRequest) -> Reply:
    body = request.body
    turn = len(body["messages"])
    return Reply(f"I cannot make out the objects (model {body['model']}, seed {body.get('seed')}, "
                 f"temperature {body.get('temperature')}, top_p {body.get('top_p')}, turn {turn})")


def _eval(capsys, server: FakeOpenAIServer, cache: Path, out: Path, prices: Path) -> tuple[int, str, str]:
    return run_eval(capsys, "--tasks", "pick_and_place", "--problems", "1", "--interpreter", "vilain",
                    "--max-cp", "0", "--models", "a,b", "--samples", "3", "--temperature", "0.7", "--top-p", "0.9",
                    "--base-url", server.base_url, "--cache-dir", str(cache), "--prices", str(prices),
                    "--max-concurrent", "2", "--rpm", "6000", "--workers", "2", "--out", str(out))


def _cache_entries(cache: Path) -> list[dict]:
    return [json.loads(path.read_text()) for path in cache.rglob("*.json")]


def test_two_models_three_samples_per_sample_cache_tokens_and_cost(tmp_path: Path, capsys) -> None:
    prices = tmp_path / "prices.json"
    prices.write_text(json.dumps(PRICES))
    cache, out = tmp_path / "cache", tmp_path / "study"
    with FakeOpenAIServer(default=_answer) as server:
        code, stdout, stderr = _eval(capsys, server, cache, out, prices)
        assert code == 0, stderr
        sent = server.chat_requests
        assert sent and {r.model for r in sent} == {"a", "b"}
        assert {r.body["temperature"] for r in sent} == {0.7} and {r.body["top_p"] for r in sent} == {0.9}

        # every episode names its model and how it was sampled
        lines = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
        assert sorted((ln["model"], ln["sample"]) for ln in lines) == [(m, k) for m in "ab" for k in range(3)]
        for ln in lines:
            usage = ln["model_usage"]
            assert usage["model"] == ln["model"]
            assert usage["sampling"] == {"temperature": 0.7, "top_p": 0.9, "sample": ln["sample"]}
            assert usage["calls"] > 0 and usage["prompt_tokens"] > 0 and usage["completion_tokens"] > 0
            assert (out / ln["episode"]).is_file() and f"-m{ln['model']}" in ln["episode"]

        # three distinct answers per problem and model, each in its own cache entry keyed by the sample
        entries = _cache_entries(cache)
        for model in "ab":
            first = {e["request"]["sample"]: e["response"]["text"] for e in entries
                     if e["request"]["model"] == model and len(e["request"]["messages"]) == 2}
            assert sorted(first) == [0, 1, 2] and len(set(first.values())) == 3

        # two model rows per task and overall, with tokens and a cost from the price table
        summary = json.loads((out / "summary.json").read_text())
        rows = {(r["task"], r["model"]): r for r in summary["rows"]}
        assert set(rows) == {(t, m) for t in ("pick_and_place", "overall") for m in "ab"}
        a, b = rows[("overall", "a")]["model_usage"], rows[("overall", "b")]["model_usage"]
        assert rows[("overall", "a")]["n"] == 3
        assert a["cost"] > 0 and b["cost"] > 0 and a["unpriced"] == []
        assert a["spent_cost"] == a["cost"]  # nothing was cached before this run
        total = summary["model_usage"]
        assert total["calls"] == a["calls"] + b["calls"] == len(sent)
        assert total["cost"] == round(a["cost"] + b["cost"], 6)
        expected_a = (a["prompt_tokens"] * 1.0 + a["completion_tokens"] * 2.0) / 1e6
        assert abs(a["cost"] - expected_a) < 1e-6
        assert summary["prices"] == PRICES and (out / "prices.json").is_file()

        report = (out / "report.md").read_text()
        assert "## Model study" in report and "| Pick and Place | `a` |" in report and "| Overall | `b` |" in report
        assert "| cost | spent |" in report

        # a rerun of a sample (here in process, as a worker runs it) answers from that sample's cache entries:
        # nothing reaches the server, and the episode is the one the sweep recorded
        recorded = json.loads((out / rows_line(lines, "b", 2)["episode"]).read_text())
        settings = MethodSettings(interpreter="vilain", cache_dir=str(cache), sample=2,
                                  model_flags={"base_url": server.base_url, "model": "b", "temperature": 0.7,
                                               "top_p": 0.9})
        problem = load_problem("pick_and_place", 1)
        spec = problem.episode_spec()
        again = run_with(settings, spec, max_cp=0, seed=2).to_dict()
        assert len(server.chat_requests) == len(sent)
    assert again["model_usage"]["cached_calls"] == again["model_usage"]["calls"] == recorded["model_usage"]["calls"]
    assert again["model_usage"]["sampling"] == recorded["model_usage"]["sampling"]

    def calls(record: dict) -> list[tuple]:
        return [(c["purpose"], c["request_key"], c["rejection"]) for a in record["attempts"] for c in a["model_calls"]]

    assert calls(again) == calls(recorded) and again["failure_mode"] == recorded["failure_mode"]


def rows_line(lines: list[dict], model: str, sample: int) -> dict:
    return next(ln for ln in lines if ln["model"] == model and ln["sample"] == sample)
