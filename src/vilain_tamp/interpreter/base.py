"""The proposer interface of Algorithm 1: ViLaIn-INITIAL and ViLaIn-REVISE, and what they answer.

A proposer turns (instruction L, observation S, domain knowledge D) into a first `Proposal` (the
observation: perception/observation.py), and revises it from the feedback of a failed planning
attempt and the earlier rounds (`History`).
A proposal is a PDDL problem text (ViLaIn-TAMP: the rules interpreter and the model-driven
ViLaIn, both `Interpreter`s) or an action sequence (the VLM-as-a-planner baseline); the
corrective loop (`interpreter/corrective.py`) and the pipeline only see this. Problems travel as
PDDL text because that is what a model writes: the pipeline validates it, and a problem that
does not parse becomes task-planner feedback for the next revision.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, Mapping, Protocol, runtime_checkable

from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.symbolic.plans import PlanStep


@dataclass
class EpisodeContext:
    """What one episode's REVISE needs from its INITIAL: the task, as it was given, and the
    proposer's own state for this episode (`data`), so no proposer has to remember episodes by
    their problem text. `initial()` returns it (`Proposal.context`); every `revise()` of the
    episode takes it; `resume()` rebuilds it for an episode read back from its record."""

    instruction: str
    observation: Observation
    knowledge: DomainKnowledge | None
    initial_problem: str = ""  # the problem INITIAL wrote (PDDL text; "" for a plan proposer)
    data: dict[str, Any] = field(default_factory=dict)  # the proposer's, for this episode only


@dataclass(frozen=True)
class Proposal:
    """One answer of a proposer: a problem text or a plan, plus what it cost and why.

    Exactly one of `problem_text` (ViLaIn-TAMP) and `plan` (the baseline) is set. `error` says
    that no usable answer could be produced (the text or plan is then the best effort);
    `infeasible` that the task cannot be done as instructed (e.g. the object fits the named
    location in no way), so corrective planning stops instead of retrying.
    """

    problem_text: str | None = None
    plan: tuple[PlanStep, ...] | None = None
    notes: tuple[str, ...] = ()  # what was done, for the episode record
    model_calls: tuple[Mapping[str, Any], ...] = ()  # per-call tokens and latency
    model_time_s: float = 0.0
    error: str | None = None
    infeasible: str | None = None
    #: the episode's context, set by `initial()` (revisions pass the same one on)
    context: EpisodeContext | None = None

    def __post_init__(self) -> None:
        if (self.problem_text is None) == (self.plan is None):
            raise ValueError("a proposal holds either a problem text or a plan")
        for name in ("notes", "model_calls") + (("plan",) if self.plan is not None else ()):
            value = getattr(self, name)
            if not isinstance(value, tuple):
                object.__setattr__(self, name, tuple(value))


@dataclass(frozen=True)
class History:
    """The earlier rounds of corrective planning: H_P and H_E of Algorithm 1, as one sequence.

    `rounds[i]` is (the i-th revision, the feedback it answered); the first answered the initial
    proposal's feedback. `problems`, `plans` and `feedbacks` are the columns.
    """

    rounds: tuple[tuple[Proposal, Feedback], ...] = ()

    def appended(self, proposal: Proposal, feedback: Feedback) -> "History":
        return History(self.rounds + ((proposal, feedback),))

    @property
    def proposals(self) -> tuple[Proposal, ...]:
        return tuple(proposal for proposal, _ in self.rounds)

    @property
    def feedbacks(self) -> tuple[Feedback, ...]:
        return tuple(feedback for _, feedback in self.rounds)

    @property
    def problems(self) -> tuple[str, ...]:
        """H_P: the revised problems' texts ("" for a round that proposed a plan)."""
        return tuple(proposal.problem_text or "" for proposal in self.proposals)

    @property
    def plans(self) -> tuple[tuple[PlanStep, ...], ...]:
        """The revised plans (empty for a round that proposed a problem)."""
        return tuple(proposal.plan or () for proposal in self.proposals)


@runtime_checkable
class Proposer(Protocol):
    """What Algorithm 1 asks of whoever proposes: ViLaIn-INITIAL and ViLaIn-REVISE.

    Both raise `ModelError` when a model call fails (no revision can fix an endpoint)."""

    name: str

    def initial(self, instruction: str, observation: Observation, knowledge: DomainKnowledge) -> Proposal:
        """The first proposal for the instruction; it carries the episode's `context`."""
        ...

    def revise(self, context: EpisodeContext, feedback: Feedback, history: History) -> Proposal:
        """A revised proposal from the latest feedback and the earlier rounds of the episode."""
        ...


class Interpreter(ABC):
    """A proposer of PDDL problems (ViLaIn-TAMP): the rules interpreter and ViLaIn."""

    name: str = "interpreter"

    @abstractmethod
    def initial(self, instruction: str, observation: Observation, knowledge: DomainKnowledge) -> Proposal:
        """Write the first problem (objects, initial state, goal) for the instruction; the answer
        carries the episode's `context`."""

    @abstractmethod
    def revise(self, context: EpisodeContext, feedback: Feedback, history: History) -> Proposal:
        """Write a revised problem from the latest feedback and the earlier rounds of the episode
        `context` (what `initial()` returned) belongs to."""

    def resume(self, instruction: str, observation: Observation, knowledge: DomainKnowledge | None,
               initial_problem: str) -> EpisodeContext:
        """The context of an episode whose initial problem was written earlier (a replayed or
        resumed episode), as `initial()` would have returned it."""
        return EpisodeContext(instruction, observation, knowledge, initial_problem)
