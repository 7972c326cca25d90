"""The initial-state estimator (paper IV-A): image, boxes, predicates and actions in, `(:init ...)` out.

The answer is checked inside a complete problem made of the estimated objects, so a fact about
an object the detector never found (a hallucination), an unknown predicate or a wrong arity is
rejected with the validator's message and suggestion, and asked for again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from vilain_tamp.interpreter.vilain.answers.pddl import check_init, read_section
from vilain_tamp.interpreter.vilain.answers.text import AnswerError
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, Speaker, converse
from vilain_tamp.interpreter.vilain.estimators.examples import Example, init_examples
from vilain_tamp.interpreter.vilain.estimators.objects import ObjectEstimate
from vilain_tamp.interpreter.vilain.estimators.prompting import (
    describe_actions,
    describe_objects,
    describe_predicates,
    describe_types,
    render,
)
from vilain_tamp.models.base import ChatMessage, ImagePart
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge
from vilain_tamp.symbolic.logic import Atom

PURPOSE = "initial_state_estimator"
EXPECTED = "Answer again with only the (:init ...) section, using only the listed objects and predicates."


@dataclass
class SectionEstimate:
    """A checked section, or the best PDDL text the model gave for it and why it was rejected."""

    value: frozenset[Atom] | None
    section: str | None  # the answer's section text when it could be read, even if invalid
    error: AnswerError | None = None
    notes: list[str] = field(default_factory=list)


def best_section(answer: str, head: str, error: AnswerError | None) -> str | None:
    if error is not None and error.section is not None:
        return error.section
    try:
        return read_section(answer, head)
    except AnswerError:
        return None


class InitialStateEstimator:
    """Asks the model for the initial state `(:init ...)` from the image and the boxes, and reads it strictly."""

    def __init__(self, speaker: Speaker, domain: Domain, *, examples: Sequence[Example] = (), retries: int = 2) -> None:
        self.speaker = speaker
        self.domain = domain
        self.examples = tuple(examples)
        self.retries = retries

    def templates(self, with_image: bool = True) -> tuple[str, ...]:
        """The templates its messages are made from (for the call records)."""
        system = "initial_state_system" if with_image else "initial_state_system_text"
        return (system, "initial_state") + (("examples_block", "example_initial_state") if self.examples else ())

    def prompt(self, objects: ObjectEstimate, knowledge: DomainKnowledge) -> str:
        boxes = "\n".join(
            f"- {obj.name}: [{', '.join(f'{v:.3f}' for v in obj.box or ())}]" + (f" ({obj.where})" if obj.where else "")
            for obj in objects.detected
        )
        fixed = "\n".join(
            f"- {obj.name}"
            + (f": {knowledge.objects[obj.label].description}" if obj.label in knowledge.objects else "")
            for obj in objects.objects
            if obj.fixed
        )
        return render(
            "initial_state",
            types=describe_types(self.domain),
            predicates=describe_predicates(self.domain, knowledge),
            actions=describe_actions(self.domain, knowledge),
            objects=describe_objects(objects.types, objects.places()),
            boxes=boxes or "(none)",
            fixed=fixed or "(none)",
            examples=init_examples(self.examples),
        )

    def estimate(
        self, image_png: bytes | None, objects: ObjectEstimate, knowledge: DomainKnowledge, ledger: CallLedger
    ) -> SectionEstimate:
        """The initial state from the image and the boxes; `image_png` None for a text-only model,
        which writes it from the boxes alone (and is told so)."""
        types = objects.types
        system, *_ = self.templates(image_png is not None)
        parts = (ImagePart(image_png),) if image_png is not None else ()
        messages = [
            ChatMessage.system(render(system)),
            ChatMessage.user(self.prompt(objects, knowledge), *parts),
        ]
        exchange = converse(
            self.speaker,
            PURPOSE,
            messages,
            lambda text: check_init(text, types, self.domain),
            ledger,
            expected=EXPECTED,
            retries=self.retries,
            templates=self.templates(image_png is not None),
        )
        if exchange.value is not None:
            return SectionEstimate(
                exchange.value,
                read_section(exchange.answer, ":init"),
                notes=[f"initial-state estimator: {len(exchange.value)} facts (answer round {exchange.rounds})"],
            )
        return SectionEstimate(
            None,
            best_section(exchange.answer, ":init", exchange.error),
            exchange.error,
            [f"initial-state estimator: no usable answer after {exchange.rounds} rounds: {exchange.error.reason}"],
        )
