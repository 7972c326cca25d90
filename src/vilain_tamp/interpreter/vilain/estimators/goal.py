"""The goal estimator (paper IV-A): instruction, objects, initial state, predicates and actions in, `(:goal ...)` out.

It needs no image: the instruction says what to reach, the objects and the initial state say
with what. The goal is checked in a complete problem (objects, the checked initial facts, the
goal); when the initial state was rejected, against the objects alone, so that a good goal is
kept even then and the best-effort problem is as complete as possible.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from vilain_tamp.interpreter.vilain.answers.pddl import check_goal, last_block
from vilain_tamp.interpreter.vilain.answers.text import AnswerError
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, Speaker, converse
from vilain_tamp.interpreter.vilain.estimators.examples import Example, goal_examples
from vilain_tamp.interpreter.vilain.estimators.initial_state import PROMPT_STYLES, best_section
from vilain_tamp.interpreter.vilain.estimators.prompting import (
    actions_as_pddl,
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
EXPECTED_AUTHORS = ("Work through it step by step again, and end with one complete (:goal (and ...)) block using "
                    "only the listed objects and predicates.")


@dataclass
class GoalEstimate:
    value: tuple[Literal, ...] | None
    section: str | None
    error: AnswerError | None = None
    notes: list[str] = field(default_factory=list)


class GoalEstimator:
    """Asks the model for the goal `(:goal ...)` from the instruction, the objects and the initial state; reads it strictly."""

    def __init__(self, speaker: Speaker, domain: Domain, *, examples: Sequence[Example] = (), retries: int = 2,
                 style: str = "project") -> None:
        if style not in PROMPT_STYLES:
            raise ValueError(f"prompt style must be one of {', '.join(PROMPT_STYLES)}, got {style!r}")
        self.speaker = speaker
        self.domain = domain
        self.examples = tuple(examples)
        self.retries = retries
        self.style = style

    def templates(self) -> tuple[str, ...]:
        """The templates its messages are made from (for the call records)."""
        examples = ("examples_block", "example_goal") if self.examples else ()
        return (("goal_authors",) if self.style == "authors" else ("goal_system", "goal")) + examples

    def _section(self, text: str) -> str:
        """The (:goal ...) of an answer: all of it (project), or its last complete block (authors)."""
        return last_block(text, ":goal") if self.style == "authors" else text

    def prompt(self, instruction: str, objects: dict[str, str], init: str, knowledge: DomainKnowledge,
               places: dict[str, str] | None = None) -> str:
        authors = self.style == "authors"
        return render(
            "goal_authors" if authors else "goal",
            instruction=instruction.strip(),
            types=describe_types(self.domain),
            predicates=describe_predicates(self.domain, knowledge),
            actions=actions_as_pddl(self.domain) if authors else describe_actions(self.domain, knowledge),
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
        messages = [ChatMessage.user(self.prompt(instruction, objects, init_shown, knowledge, places))]
        if self.style == "project":  # the authors ask in one user turn
            messages.insert(0, ChatMessage.system(render("goal_system")))
        exchange = converse(
            self.speaker,
            PURPOSE,
            messages,
            lambda text: check_goal(self._section(text), objects, checked, self.domain).goal,
            ledger,
            expected=EXPECTED_AUTHORS if self.style == "authors" else EXPECTED,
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
            best_section(exchange.answer, ":goal", exchange.error, self._section),
            exchange.error,
            [f"goal estimator: no usable answer after {exchange.rounds} rounds: {exchange.rejection().reason}"],
        )
