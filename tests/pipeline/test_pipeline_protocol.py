"""The protocols an episode runs under, and an episode started from a given problem.

The robust default re-asks an unusable answer inside its stage (one attempt, three calls); under
`paper` the same answer is one failed attempt (tests/evaluation/test_sweep_protocol.py runs the
paper protocol as a sweep). `run --initial-problem` starts Algorithm 1 from a recorded wrong
interpretation, and the rules reviser repairs it from the motion level's feedback.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.support.openai_server import FakeOpenAIServer
from tests.support.recorded_failures import crowd_location, with_recorded_failure
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.cli import main
from vilain_tamp.pipeline.methods import MethodSettings, run_with


@pytest.fixture(autouse=True)
def _offline(monkeypatch):
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "HTTP_PROXY", "HTTPS_PROXY", "http_proxy", "https_proxy"):
        monkeypatch.delenv(name, raising=False)


@pytest.mark.parametrize("protocol, rounds", [("robust", [1, 2, 3]), ("paper", [1])])
def test_an_unusable_answer_is_asked_again_or_is_a_failed_attempt(protocol, rounds) -> None:
    spec = load_problem("pick_and_place", 1).episode_spec()
    with FakeOpenAIServer() as server:
        server.push("I see a kitchen.", "still a kitchen", "only a kitchen")
        settings = MethodSettings(interpreter="vilain", protocol=protocol, cache_dir=None, icl=1, icl_source="other",
                                  model_flags={"base_url": server.base_url, "model": "fake-vlm"})
        record = run_with(settings, spec, max_cp=0, seed=0)
        assert len(server.chat_requests) == len(rounds)
    assert record.protocol == protocol and len(record.attempts) == 1 and record.tp_attempts == 1
    assert [call["round"] for call in record.attempts[0].model_calls] == rounds
    assert record.failure_mode == "task_planning"
    assert record.icl_examples == ["pick_obstacle_dual/01"]  # the record names the example shown


def test_run_from_a_recorded_failure_of_an_obstacle_problem_is_repaired_by_the_rules_reviser(tmp_path: Path,
                                                                                              capsys) -> None:
    bench = with_recorded_failure(tmp_path / "bench", "pick_obstacle_dual", 1, ("(isNotFree plate)",))
    crowd_location(bench, "pick_obstacle_dual", 1, "plate", 0.12, 0.02)  # no room beside the tomato
    failure = bench / "pick_obstacle_dual" / "01" / "recorded_failures" / "01.pddl"
    code = main(["run", "--benchmark", str(bench), "--task", "pick_obstacle_dual", "--problem", "1",
                 "--initial-problem", str(failure), "--protocol", "paper", "--motion-queries", "2000", "--json"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 0 and summary["success"] and summary["protocol"] == "paper"
    assert summary["initial_problem"] == str(failure)
    first, second = summary["attempts"]
    assert first["notes"][0].startswith("initial problem given") and first["feedback"]["reason"] == "no_room"
    assert any(note.startswith("added (isNotFree plate)") for note in second["notes"])

    (tmp_path / "bad.pddl").write_bytes(b"(define \xff")
    assert main(["run", "--task", "pick_and_place", "--problem", "1", "--initial-problem",
                 str(tmp_path / "bad.pddl")]) == 2
    assert "--initial-problem:" in capsys.readouterr().err
