"""Corrective planning stops when retrying cannot help, with the reason as data."""

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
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


def test_a_revision_that_changes_nothing_stops_with_no_progress():
    # only a_bot may act, and plate2 (far layout) is out of its reach: the reviser adds
    # CanNotReach, the planner finds no plan, the fact is withdrawn, and the problem is back
    record = _run("pick_and_place", 8, robots=("a_bot",))
    assert not record.success
    assert record.stop is not None and record.stop.kind == "no_progress"
    # attempt 2 is the initial problem again: its result is reused, not planned again, and the
    # reviser, having withdrawn its only candidate fact, then changes nothing
    assert len(record.attempts) == 3
    assert record.attempts[2].problem_text == record.attempts[0].problem_text
    assert record.attempts[2].stats.reused_attempt == 0 and record.attempts[2].stats.tp_attempts == 0
    assert record.tp_attempts == 2
    assert record.stop.message == "the revision changes nothing"
    assert any(note.startswith("corrective planning stopped") for note in record.attempts[-1].notes)
    # bounded effort, not a timed assertion: one motion-planning call in all (the repeat is reused)
    assert record.mp_attempts == 1


def test_a_reviser_may_come_back_to_a_tried_problem_and_go_on_from_there():
    """The loop on a plain callable, with the real rules reviser: serving fails; blaming the bowl
    makes the problem unsolvable, so the reviser withdraws that fact (the initial problem again)
    and then blames the cutting board, which works. The loop must let it get there."""
    from vilain_tamp.contract.feedback import Feedback
    from vilain_tamp.interpreter.corrective import corrective_loop
    from vilain_tamp.perception.observation import Observation
    from vilain_tamp.pipeline.run import proposal_key
    from vilain_tamp.symbolic.problem import parse_problem
    from vilain_tamp.tamp.solve import TampResult

    problem = load_problem("slice_and_serve", 1)
    interpreter = RulesInterpreter(DOMAIN, KNOWLEDGE)
    initial = interpreter.initial(problem.instruction, Observation(scene=problem.scene()), None)

    def facts(proposal):
        return {str(atom) for atom in parse_problem(proposal.problem_text, DOMAIN).problem.init}

    def realise(proposal):
        if "(CanNotReach a_bot cucumber bowl)" in facts(proposal):
            return TampResult(False, [], [], Feedback("task_planner", "unsolvable", "", "", "no plan"))
        if "(CanNotReach a_bot cucumber cutting_board)" in facts(proposal):
            return TampResult(True, [], [], None)
        serve = Feedback("motion", "motion_failure", "", "", "serving failed", failed_step=7, failed_action="serve_food",
                         robot="a_bot", objects=("cucumber", "cutting_board", "bowl"), reason="no_ik",
                         details={"step_robot": "a_bot"})
        return TampResult(False, [], [], serve)

    loop = corrective_loop(interpreter, initial.context, initial, realise, 4, key=proposal_key(DOMAIN))
    assert loop.result.success and loop.stop is None
    rounds = loop.rounds
    assert rounds[2].proposal.problem_text == rounds[0].proposal.problem_text  # back at the start, not planned again
    assert rounds[2].reused == 0 and rounds[3].reused is None


def test_an_infeasible_instruction_stops_after_the_first_failure():
    record = _run("slice_food", 2, instruction="Put the carrot in the bowl.")
    assert not record.success and record.stop.kind == "infeasible"
    assert "the carrot rests on the rim of the bowl" in record.stop.message
    assert len(record.attempts) == 1


def test_a_record_without_a_stop_reads_back():
    record = _run("pick_and_place", 1)
    assert record.success and record.stop is None
    data = record.to_dict()
    del data["stop"]  # records written before the field existed
    assert type(record).from_dict(data).stop is None
