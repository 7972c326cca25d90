"""The goal estimator (paper IV-A): instruction, objects, initial state, predicates and actions in, `(:goal ...)` out.

It needs no image: the instruction says what to reach, the objects and the initial state say
with what. The goal is checked in a complete problem (objects, the checked initial facts, the
goal); when the initial state was rejected, against the objects alone, so that a good goal is
kept even then and the best-effort problem is as complete as possible.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from vilain_tamp.interpreter.vilain.answers.pddl import check_goal
from vilain_tamp.interpreter.vilain.answers.text import AnswerError
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, Speaker, converse
from vilain_tamp.interpreter.vilain.estimators.examples import Example, goal_examples
from vilain_tamp.interpreter.vilain.estimators.initial_state import best_section
from vilain_tamp.interpreter.vilain.estimators.prompting import (
    describe_actions,
    describe_objects,
    describe_predicates,
    describe_types,
    render,
)
from vilain_tamp.models.base import ChatMessage
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.symbolic.logic import Atom, Literal

PURPOSE = "goal_estimator"
EXPECTED = "Answer again with only the (:goal (and ...)) section, using only the listed objects and predicates."


@dataclass
class GoalEstimate:
    value: tuple[Literal, ...] | None
    section: str | None
    error: AnswerError | None = None
    notes: list[str] = field(default_factory=list)


class GoalEstimator:
    """Asks the model for the goal `(:goal ...)` from the instruction, the objects and the initial state; reads it strictly."""

    def __init__(self, speaker: Speaker, domain: Domain, *, examples: Sequence[Example] = (), retries: int = 2) -> None:
        self.speaker = speaker
        self.domain = domain
        self.examples = tuple(examples)
        self.retries = retries

    def templates(self) -> tuple[str, ...]:
        """The templates its messages are made from (for the call records)."""
        return ("goal_system", "goal") + (("examples_block", "example_goal") if self.examples else ())

    def prompt(self, instruction: str, objects: dict[str, str], init: str, knowledge: DomainKnowledge,
               places: dict[str, str] | None = None) -> str:
        return render(
            "goal",
            instruction=instruction.strip(),
            types=describe_types(self.domain),
            predicates=describe_predicates(self.domain, knowledge),
            actions=describe_actions(self.domain, knowledge),
            objects=describe_objects(objects, places),
            init=init,
            examples=goal_examples(self.examples),
        )

    def estimate(
        self,
        instruction: str,
        objects: dict[str, str],
        init: frozenset[Atom] | None,
        init_shown: str,
        knowledge: DomainKnowledge,
        ledger: CallLedger,
        places: dict[str, str] | None = None,
    ) -> GoalEstimate:
        """`init` is the checked initial state (None when it was rejected); `init_shown` the text shown."""
        checked = init if init is not None else frozenset()
        messages = [
            ChatMessage.system(render("goal_system")),
            ChatMessage.user(self.prompt(instruction, objects, init_shown, knowledge, places)),
        ]
        exchange = converse(
            self.speaker,
            PURPOSE,
            messages,
            lambda text: check_goal(text, objects, checked, self.domain).goal,
            ledger,
            expected=EXPECTED,
            retries=self.retries,
            templates=self.templates(),
        )
        if exchange.value is not None:
            return GoalEstimate(
                exchange.value,
                None,
                notes=[f"goal estimator: {len(exchange.value)} goal literals (answer round {exchange.rounds})"],
            )
        return GoalEstimate(
            None,
            best_section(exchange.answer, ":goal", exchange.error),
            exchange.error,
            [f"goal estimator: no usable answer after {exchange.rounds} rounds: {exchange.error.reason}"],
        )
