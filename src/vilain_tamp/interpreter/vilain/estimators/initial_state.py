"""The initial-state estimator (paper IV-A): image, boxes, predicates and actions in, `(:init ...)` out.

The answer is checked inside a complete problem made of the estimated objects, so a fact about
an object the detector never found (a hallucination), an unknown predicate or a wrong arity is
rejected with the validator's message and suggestion, and asked for again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

from vilain_tamp.interpreter.vilain.answers.pddl import check_init, last_block, read_section
from vilain_tamp.interpreter.vilain.answers.text import AnswerError
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, Speaker, converse
from vilain_tamp.interpreter.vilain.estimators.examples import Example, init_examples
from vilain_tamp.interpreter.vilain.estimators.objects import ObjectEstimate
from vilain_tamp.interpreter.vilain.estimators.prompting import (
    actions_as_pddl,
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
EXPECTED_AUTHORS = ("Work through it step by step again, and end with one complete (:init ...) block using only the "
                    "listed objects and predicates.")
PROMPT_STYLES = ("project", "authors")
Box = tuple[float, float, float, float]


def pixel_box(box: Sequence[float], size: tuple[int, int]) -> str:
    """A normalised box in pixels of an image of `size`, as the authors' prompts show boxes."""
    width, height = size
    return "[" + ", ".join(str(round(v * (width if k % 2 == 0 else height))) for k, v in enumerate(box)) + "]"


@dataclass
class SectionEstimate:
    """A checked section, or the best PDDL text the model gave for it and why it was rejected."""

    value: frozenset[Atom] | None
    section: str | None  # the answer's section text when it could be read, even if invalid
    error: AnswerError | None = None
    notes: list[str] = field(default_factory=list)


def best_section(answer: str, head: str, error: AnswerError | None,
                 extract: Callable[[str], str] = lambda text: text) -> str | None:
    """The PDDL section of a rejected answer, for the best-effort problem (`extract` finds it in
    an answer that reasons first)."""
    if error is not None and error.section is not None:
        return error.section
    try:
        return read_section(extract(answer), head)
    except AnswerError:
        return None


class InitialStateEstimator:
    """Asks the model for the initial state `(:init ...)` from the image and the boxes, and reads it strictly."""

    def __init__(self, speaker: Speaker, domain: Domain, *, examples: Sequence[Example] = (), retries: int = 2,
                 style: str = "project", fixed_boxes: Mapping[str, Box] | None = None) -> None:
        if style not in PROMPT_STYLES:
            raise ValueError(f"prompt style must be one of {', '.join(PROMPT_STYLES)}, got {style!r}")
        self.speaker = speaker
        self.domain = domain
        self.examples = tuple(examples)
        self.retries = retries
        self.style = style
        #: the fixed objects' boxes in the image, where known (the authors' prompts show them)
        self.fixed_boxes = dict(fixed_boxes or {})

    def templates(self, with_image: bool = True) -> tuple[str, ...]:
        """The templates its messages are made from (for the call records)."""
        examples = ("examples_block", "example_initial_state") if self.examples else ()
        if self.style == "authors":  # one user turn, as the authors ask: no system message
            return ("initial_state_authors",) + examples
        system = "initial_state_system" if with_image else "initial_state_system_text"
        return (system, "initial_state") + examples

    def _section(self, text: str) -> str:
        """The (:init ...) of an answer: all of it (project), or its last complete block (authors)."""
        return last_block(text, ":init") if self.style == "authors" else text

    def authors_prompt(self, objects: ObjectEstimate, knowledge: DomainKnowledge) -> str:
        """The authors' way: reasoning asked for first, the actions as PDDL, every box in pixels."""
        size = objects.image_size or (1, 1)
        fixed = {obj.name for obj in objects.objects if obj.fixed}  # never a movable object's box given
        boxes = [f"- {name}: {pixel_box(box, size)}" for name, box in self.fixed_boxes.items() if name in fixed]
        boxes += [f"- {obj.name}: {pixel_box(obj.box, size)}" for obj in objects.detected if obj.box is not None]
        return render(
            "initial_state_authors",
            types=describe_types(self.domain),
            predicates=describe_predicates(self.domain, knowledge),
            actions=actions_as_pddl(self.domain),
            objects=describe_objects(objects.types, objects.places()),
            boxes="\n".join(boxes) or "(none)",
            image_size=f"{size[0]} x {size[1]}",
            examples=init_examples(self.examples),
        )

    def prompt(self, objects: ObjectEstimate, knowledge: DomainKnowledge) -> str:
        if self.style == "authors":
            return self.authors_prompt(objects, knowledge)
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
        parts = (ImagePart(image_png),) if image_png is not None else ()
        messages = [ChatMessage.user(self.prompt(objects, knowledge), *parts)]
        if self.style == "project":
            messages.insert(0, ChatMessage.system(render(self.templates(image_png is not None)[0])))
        exchange = converse(
            self.speaker,
            PURPOSE,
            messages,
            lambda text: check_init(self._section(text), types, self.domain),
            ledger,
            expected=EXPECTED_AUTHORS if self.style == "authors" else EXPECTED,
            retries=self.retries,
            templates=self.templates(image_png is not None),
        )
        if exchange.value is not None:
            return SectionEstimate(
                exchange.value,
                read_section(self._section(exchange.answer), ":init"),
                notes=[f"initial-state estimator: {len(exchange.value)} facts (answer round {exchange.rounds})"],
            )
        return SectionEstimate(
            None,
            best_section(exchange.answer, ":init", exchange.error, self._section),
            exchange.error,
            [f"initial-state estimator: no usable answer after {exchange.rounds} rounds: "
             f"{exchange.rejection().reason}"],
        )
