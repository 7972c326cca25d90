"""Algorithm 1's loop, corrective planning: realise a proposal; while it fails and rounds remain,
revise it from the latest feedback and the history, and realise the revision.

A small function over plain callables, as a motion planner is over its sampler and collision
checker: the proposer (its first answer is given; ViLaIn-REVISE is called), `realise` (TAMP on a
problem, the motion level on a plan: anything whose outcome has `success` and `feedback`), a
`key` that makes proposals comparable, and the `Policy` that says when to stop before the budget.
The pipeline runs episodes with it (`pipeline/run.py`), the benchmark builder checks ground
truths with it (`curation/build.py`). It keeps no records: `on_round` sees every round as it ends,
and the answer is the rounds, why the loop stopped and the notes that close the last round.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Generic, Hashable, Protocol, TypeVar

from vilain_tamp.contract.feedback import Feedback, FeedbackSource
from vilain_tamp.contract.stop import Stop, StopKind
from vilain_tamp.interpreter.base import EpisodeContext, History, Proposal, Proposer
from vilain_tamp.models.base import ModelError

__all__ = ["PAPER", "STOP_EARLY", "Correction", "Outcome", "Policy", "Round", "corrective_loop"]


class Outcome(Protocol):
    """What realising a proposal answers (a `TampResult`): whether it worked, and if not, why.
    Read-only, so a frozen record matches."""

    @property
    def success(self) -> bool: ...

    @property
    def feedback(self) -> Feedback | None: ...


R = TypeVar("R", bound=Outcome)


@dataclass(frozen=True)
class Policy:
    """When corrective planning stops before its budget, and what it may take from earlier rounds."""

    name: str
    #: stop when the proposer says the task cannot be done as instructed (`Proposal.infeasible`)
    stop_if_infeasible: bool = True
    #: stop when a revision changes nothing (its key equals that of the proposal it revises)
    stop_if_unchanged: bool = True
    #: a proposal tried before is not realised again: the earlier result is the round's answer
    reuse_results: bool = True
    #: stop when a proposal tried before comes back more than this many times (None: never)
    max_returns: int | None = 1
    #: stop after this many failures in a row at the same motion step for the same reason (None: never)
    same_failure_limit: int | None = 3
    #: the feedback revised at all (None: every feedback); a round failing otherwise ends the loop
    revises: Callable[[Feedback], bool] | None = None


#: what an episode runs: stop as soon as retrying cannot help (docs/design.md, section 1)
STOP_EARLY = Policy("stop_early")

#: the paper's Algorithm 1 as written: revise until a plan is found or N_CP,max revisions were made,
#: realising every revision (no early stop, no earlier result taken for a proposal tried before)
PAPER = Policy("paper", stop_if_infeasible=False, stop_if_unchanged=False, reuse_results=False, max_returns=None,
               same_failure_limit=None)


@dataclass(frozen=True)
class Round(Generic[R]):
    """One proposal and what realising it gave (attempt `index`: 0 the first proposal, k the k-th revision)."""

    index: int
    proposal: Proposal
    result: R
    #: the earlier round whose result this one takes, the same proposal not being realised again
    reused: int | None = None


@dataclass(frozen=True)
class Correction(Generic[R]):
    """The rounds of one run of the loop and why it ended early (`stop`, None: success or budget)."""

    rounds: tuple[Round[R], ...]
    stop: Stop | None = None
    #: notes for the last round when the loop stopped early: the refused revision's, then the stop's
    closing_notes: tuple[str, ...] = ()
    #: the failed model call that ended the loop (no revision can fix an endpoint); `stop` is then None
    error: ModelError | None = None

    @property
    def result(self) -> R:
        return self.rounds[-1].result

    @property
    def proposal(self) -> Proposal:
        """The last proposal realised (or reused): what the result answers."""
        return self.rounds[-1].proposal


def corrective_loop(proposer: Proposer, context: EpisodeContext, first: Proposal, realise: Callable[[Proposal], R],
                    max_cp: int, *, policy: Policy = STOP_EARLY, key: Callable[[Proposal], Hashable] | None = None,
                    on_round: Callable[[Round[R]], None] | None = None) -> Correction[R]:
    """Realise `first`; while the result fails and fewer than `max_cp` revisions were made, revise
    (ViLaIn-REVISE with the episode's `context`, the latest feedback and the history H_P, H_E) and
    realise the revision, stopping early as `policy` says.

    With `STOP_EARLY`: a revision that brings back a proposal already tried is not realised again:
    its earlier result is the round's answer (a reviser may withdraw a fact and go on from there).
    The loop stops, with the reason as data, when the proposer says the task is infeasible as
    instructed; when a revision changes nothing, or brings the same proposal back a second time;
    or when three attempts in a row fail at the same step for the same reason (`no_progress`).
    `key` makes proposals comparable (None: never compared; a proposal with `error` set never
    equals another). A `ModelError` from REVISE ends the loop with `error` set.
    """
    rounds: list[Round[R]] = []
    tried: dict[Hashable, Round[R]] = {}
    returns: dict[Hashable, int] = {}

    def add(done: Round[R]) -> None:
        rounds.append(done)
        if done.reused is None and (k := _key(key, done.proposal)) is not None:
            tried.setdefault(k, done)
        if on_round is not None:
            on_round(done)

    def ended(stop: Stop | None = None, notes: tuple[str, ...] = (),
              error: ModelError | None = None) -> Correction[R]:
        return Correction(tuple(rounds), stop, notes, error)

    add(Round(0, first, realise(first)))
    history = History()
    while not rounds[-1].result.success and len(rounds) - 1 < max_cp:
        latest = rounds[-1]
        feedback = latest.result.feedback
        if policy.revises is not None and (feedback is None or not policy.revises(feedback)):
            source = feedback.source if feedback is not None else "no"
            return ended(Stop(StopKind.NOT_REVISED, f"the {policy.name} policy does not revise {source} feedback",
                              latest.index))
        assert feedback is not None  # every failed realisation carries feedback
        try:
            revised = proposer.revise(context, feedback, history)
        except ModelError as error:  # no revision can fix an endpoint: the loop ends here
            return ended(error=error)
        history = history.appended(revised, feedback)  # H_P and H_E of Algorithm 1
        k = _key(key, revised)
        stop = _refusal(policy, revised, k, _key(key, latest.proposal), tried, returns, latest.index)
        if stop is not None:
            return ended(stop, (*revised.notes, f"corrective planning stopped: {stop.message}"))
        index = len(rounds)
        if k is not None and k in tried:
            returns[k] = returns.get(k, 0) + 1
        if k is not None and k in tried and policy.reuse_results:  # its answer is known: not realised again
            add(Round(index, revised, tried[k].result, reused=tried[k].index))
        else:
            add(Round(index, revised, realise(revised)))
        stop = _same_failure(policy, rounds)
        if stop is not None:
            return ended(stop, (f"corrective planning stopped: {stop.message}",))
    return ended()


def _key(key: Callable[[Proposal], Hashable] | None, proposal: Proposal) -> Hashable | None:
    """The proposal's comparison key; None (never equal to another) for a proposal that carries
    an error, since two failures to produce anything are not the same answer."""
    if key is None or proposal.error:
        return None
    return key(proposal)


def _refusal(policy: Policy, revised: Proposal, k: Hashable | None, previous: Hashable | None,
             tried: dict[Hashable, Round[Any]], returns: dict[Hashable, int], after: int) -> Stop | None:
    """Why the revision is not realised (the loop stops), or None."""
    if policy.stop_if_infeasible and revised.infeasible:  # the proposer says retrying cannot help
        return Stop(StopKind.INFEASIBLE, revised.infeasible, after)
    if policy.stop_if_unchanged and k is not None and k == previous:
        return Stop(StopKind.NO_PROGRESS, "the revision changes nothing", after)
    if policy.max_returns is not None and k is not None and k in tried and returns.get(k, 0) >= policy.max_returns:
        return Stop(StopKind.NO_PROGRESS,
                    f"the revision brings back the proposal of attempt {tried[k].index} a second time", after)
    return None


_IN_WORDS = {2: "two", 3: "three", 4: "four", 5: "five"}


def _same_failure(policy: Policy, rounds: list[Round[Any]]) -> Stop | None:
    """`no_progress` when the last `policy.same_failure_limit` rounds failed at the same motion step
    for the same reason, else None."""
    n = policy.same_failure_limit
    if n is None or rounds[-1].result.success:
        return None
    causes = [_cause(done.result.feedback) for done in rounds[-n:]]
    if len(causes) < n or causes[0] is None or len(set(causes)) != 1:
        return None
    step, reason, pair = causes[0]
    return Stop(StopKind.NO_PROGRESS, f"{_IN_WORDS.get(n, str(n))} attempts in a row failed at '{step}' for the same "
                                      f"reason ({reason}{', ' + ' - '.join(pair) if pair else ''})", rounds[-1].index)


def _cause(feedback: Feedback | None) -> tuple[str, str, tuple[str, ...]] | None:
    """What a motion failure is: the failed step, the reason and the pair (None for other feedback)."""
    if feedback is None or feedback.source is not FeedbackSource.MOTION or feedback.failed_action is None:
        return None
    robot = feedback.step_robot or feedback.robot or ""
    step = " ".join([feedback.failed_action, str(robot), *feedback.objects])
    return step, str(feedback.reason), tuple(feedback.collision or ())
