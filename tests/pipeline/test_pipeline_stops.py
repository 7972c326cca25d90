"""Corrective planning stops when retrying cannot help, with the reason as data."""

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.interpreter.rules import RulesInterpreter
from vilain_tamp.pipeline.episode import EpisodeSpec
from vilain_tamp.pipeline.run import run_episode
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.knowledge import load_knowledge

DOMAIN = load_domain()
KNOWLEDGE = load_knowledge()


def _run(task: str, number: int, instruction: str | None = None, robots=None, max_cp: int = 3):
    problem = load_problem(task, number)
    spec = EpisodeSpec(instruction or problem.instruction, problem.scene(), None, robots or problem.robots)
    return run_episode(RulesInterpreter(DOMAIN, KNOWLEDGE), spec, max_cp=max_cp)


def test_a_revision_that_brings_back_a_tried_problem_stops_with_no_progress():
    # only a_bot may act, and plate2 (far layout) is out of its reach: the reviser adds
    # CanNotReach, the planner finds no plan, the fact is withdrawn, and the problem is back
    record = _run("pick_and_place", 8, robots=("a_bot",))
    assert not record.success
    assert record.stop is not None and record.stop["kind"] == "no_progress"
    assert "reproduces the proposal of attempt 0" in record.stop["message"]
    assert len(record.attempts) == 2  # the repeat was not planned again
    assert any(note.startswith("corrective planning stopped") for note in record.attempts[-1].notes)
    assert record.time["task_planning_s"] + record.time["motion_planning_s"] < 10.0


def test_an_infeasible_instruction_stops_after_the_first_failure():
    record = _run("slice_food", 2, instruction="Put the carrot in the bowl.")
    assert not record.success and record.stop["kind"] == "infeasible"
    assert "does not fit the bowl" in record.stop["message"]
    assert len(record.attempts) == 1


def test_a_record_without_a_stop_reads_back():
    record = _run("pick_and_place", 1)
    assert record.success and record.stop is None
    data = record.to_dict()
    del data["stop"]  # records written before the field existed
    assert type(record).from_dict(data).stop is None
