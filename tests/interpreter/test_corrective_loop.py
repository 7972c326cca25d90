"""The corrective loop on plain callables: its stopping policy, the history it keeps, the rounds it returns."""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.interpreter.base import EpisodeContext, History, Proposal
from vilain_tamp.interpreter.corrective import PAPER, STOP_EARLY, Policy, corrective_loop
from vilain_tamp.models.base import ModelError
from vilain_tamp.perception.observation import Observation

CONTEXT = EpisodeContext("Put the apple on the plate.", Observation(), None)


@dataclass
class Outcome:
    success: bool
    feedback: Feedback | None = None


def stuck(step: str = "pick") -> Feedback:
    return Feedback("motion", "motion_failure", "", "", f"{step} failed", failed_action=step, robot="a_bot",
                    objects=("apple", "tray"), reason="no_ik")


@dataclass
class Counting:
    """Proposes problem text "p1", "p2", ... (or what `answers` says), remembering what it was given."""

    answers: list[Proposal] = field(default_factory=list)
    histories: list[History] = field(default_factory=list)
    name: str = "counting"

    def initial(self, instruction, observation, knowledge) -> Proposal:
        return Proposal(problem_text="p0", context=CONTEXT)

    def revise(self, context, feedback, history) -> Proposal:
        self.histories.append(history)
        if self.answers:
            return self.answers.pop(0)
        return Proposal(problem_text=f"p{len(history.rounds) + 1}", notes=(f"revised {len(history.rounds)}",))


def text(proposal: Proposal):
    return proposal.problem_text


def test_three_failures_at_the_same_step_stop_with_no_progress_unless_the_policy_goes_on() -> None:
    proposer = Counting()
    loop = corrective_loop(proposer, CONTEXT, proposer.initial("", None, None), lambda p: Outcome(False, stuck()), 5,
                           key=text)
    assert [r.index for r in loop.rounds] == [0, 1, 2] and loop.stop.kind == "no_progress"
    assert loop.stop.message.startswith("three attempts in a row failed at 'pick a_bot apple tray'")
    assert loop.closing_notes == (f"corrective planning stopped: {loop.stop.message}",)
    patient = Policy("patient", same_failure_limit=None)
    loop = corrective_loop(Counting(), CONTEXT, Proposal(problem_text="p0"), lambda p: Outcome(False, stuck()), 5,
                           policy=patient, key=text)
    assert len(loop.rounds) == 6 and loop.stop is None  # the whole budget: N_CP,max revisions


def test_the_history_holds_every_revision_with_the_feedback_it_answered() -> None:
    proposer = Counting()
    feedbacks = [stuck("pick"), stuck("place"), None]
    results = iter([Outcome(False, feedbacks[0]), Outcome(False, feedbacks[1]), Outcome(True)])
    loop = corrective_loop(proposer, CONTEXT, Proposal(problem_text="p0"), lambda p: next(results), 3, key=text)
    assert loop.result.success and loop.stop is None and text(loop.proposal) == "p2"
    last = proposer.histories[-1]
    assert last.problems == ("p1",) and last.feedbacks == (feedbacks[0],)
    assert [text(r.proposal) for r in loop.rounds] == ["p0", "p1", "p2"]


def test_a_tried_proposal_is_reused_once_and_refused_the_second_time() -> None:
    p1 = Proposal(problem_text="p1")
    again = Proposal(problem_text="p0", notes=("back to the start",))
    proposer = Counting(answers=[p1, again, p1, again])
    realised: list[str] = []

    def realise(proposal: Proposal) -> Outcome:
        realised.append(proposal.problem_text)
        return Outcome(False, stuck("pick" if proposal.problem_text == "p0" else "place"))

    loop = corrective_loop(proposer, CONTEXT, Proposal(problem_text="p0"), realise, 5, key=text)
    assert realised == ["p0", "p1"]  # p0's second coming is not planned again
    assert [r.reused for r in loop.rounds] == [None, None, 0, 1] and loop.rounds[2].result is loop.rounds[0].result
    assert loop.stop.message == "the revision brings back the proposal of attempt 0 a second time"
    assert loop.closing_notes[0] == "back to the start"


@pytest.mark.parametrize("answer, kind", [
    (Proposal(problem_text="p1", infeasible="the apple fits nowhere"), "infeasible"),
    (Proposal(problem_text="p0"), "no_progress"),
])
def test_a_revision_that_cannot_help_is_not_realised(answer: Proposal, kind: str) -> None:
    calls: list[Proposal] = []
    loop = corrective_loop(Counting(answers=[answer]), CONTEXT, Proposal(problem_text="p0"),
                           lambda p: calls.append(p) or Outcome(False, stuck()), 3, key=text)
    assert loop.stop.kind == kind and len(calls) == 1 and len(loop.rounds) == 1
    # the paper's loop would go on: a policy without early stops realises the revision
    paper_like = Policy("no_early_stop", stop_if_infeasible=False, stop_if_unchanged=False, reuse_results=False,
                        max_returns=None, same_failure_limit=None)
    loop = corrective_loop(Counting(answers=[answer]), CONTEXT, Proposal(problem_text="p0"),
                           lambda p: Outcome(False, stuck()), 1, policy=paper_like, key=text)
    assert len(loop.rounds) == 2 and loop.stop is None


def test_a_policy_may_revise_only_some_feedback_and_a_model_error_ends_the_loop() -> None:
    planner = Feedback("task_planner", "unsolvable", "", "", "no plan")
    motion_only = Policy("motion_only", revises=lambda feedback: feedback.source == "motion")
    loop = corrective_loop(Counting(), CONTEXT, Proposal(problem_text="p0"), lambda p: Outcome(False, planner), 3,
                           policy=motion_only)
    assert len(loop.rounds) == 1 and loop.stop.kind == "not_revised"

    class Down(Counting):
        def revise(self, context, feedback, history):
            raise ModelError("endpoint", "the endpoint is down")

    loop = corrective_loop(Down(), CONTEXT, Proposal(problem_text="p0"), lambda p: Outcome(False, stuck()), 3)
    assert loop.stop is None and str(loop.error) == "the endpoint is down" and len(loop.rounds) == 1
    assert STOP_EARLY.same_failure_limit == 3


def test_a_proposal_is_a_problem_or_a_plan() -> None:
    with pytest.raises(ValueError):
        Proposal()
    with pytest.raises(ValueError):
        Proposal(problem_text="(define (problem p))", plan=())
    assert Proposal(plan=[], notes=["n"]).plan == () and Proposal(plan=[]).notes == ()


def test_the_paper_policy_makes_every_revision_and_plans_each_one() -> None:
    """Algorithm 1 as written: unchanged, repeated and infeasible revisions are all realised, none reused."""
    answers = [Proposal(problem_text="p0"), Proposal(problem_text="p0"), Proposal(problem_text="p1", infeasible="no"),
               Proposal(problem_text="p0")]
    realised: list[str] = []
    loop = corrective_loop(Counting(answers=answers), CONTEXT, Proposal(problem_text="p0"),
                           lambda p: realised.append(p.problem_text) or Outcome(False, stuck()), 4, policy=PAPER,
                           key=text)
    assert realised == ["p0", "p0", "p0", "p1", "p0"] and loop.stop is None
    assert [r.reused for r in loop.rounds] == [None] * 5
