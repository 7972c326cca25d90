"""The object estimator (paper IV-A): labelled boxes from the detector model, then the objects O.

The detector is asked only for the objects that change from task to task (foods, tools, plates,
bowls); the fixed objects of the kitchen, whose positions are known (paper V-A), are added
without asking: the arms (all robots of the knowledge, or only `observation.robots` for a task
that restricts them, so a single-arm problem never mentions the other arm) and the tray, the
cutting board and the knife holder, which every scene of the benchmark has in the same place.
Boxes of one label that overlap by IoU > 0.5 are one object seen twice; the rest are numbered from
left to right in the image (plate, plate2, ...: the box centres' x, then y), whatever order the
detector listed them in, and each numbered object carries its place in words ("the second plate
from the left"), which the initial-state and goal estimators are shown, so that "the second
plate" of an instruction and plate2 of the problem mean the same object.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

from vilain_tamp.interpreter.vilain.answers.boxes import (
    BOX_FORMATS,
    BOXES_FORM,
    BOXES_SCHEMA,
    QWEN_FORM,
    LabelledBox,
    image_size,
    qwen_input_size,
    read_boxes,
)
from vilain_tamp.interpreter.vilain.answers.text import AnswerError
from vilain_tamp.interpreter.vilain.estimators.conversation import CallLedger, Speaker, converse
from vilain_tamp.interpreter.vilain.estimators.prompting import render
from vilain_tamp.models.base import ChatMessage, ImagePart
from vilain_tamp.symbolic import names
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.knowledge import DomainKnowledge

PURPOSE = "object_estimator"
ROBOT_TYPE = "robot"
FIXED_LOCATIONS = ("tray", "cutting_board", "knife_holder")
DUPLICATE_IOU = 0.5
#: the user turn's template for each box format asked for (auto asks as normalised, reads either)
PROMPTS = {"normalised": "object_estimator", "qwen": "object_estimator_qwen", "auto": "object_estimator"}

_NUMBERED = re.compile(r"(.*?[a-z])_?(\d+)\Z")


@dataclass(frozen=True)
class SceneObject:
    """An object of the problem: its PDDL name, the label it was detected as, and its box if detected."""

    name: str
    label: str
    type: str
    box: tuple[float, float, float, float] | None = None  # normalised; None for fixed objects
    where: str = ""  # for one of several of a label: its place in the image, in words

    @property
    def fixed(self) -> bool:
        return self.box is None


@dataclass
class ObjectEstimate:
    """O, with the boxes the initial-state estimator is shown; `error` when detection failed."""

    objects: list[SceneObject]
    notes: list[str] = field(default_factory=list)
    error: AnswerError | None = None
    answer: str = ""
    #: the form the boxes were read in ("normalised" or "qwen"; "" when none were read)
    box_format: str = ""
    #: (width, height) of the image the detector was sent, and of the input a Qwen model made of it
    image_size: tuple[int, int] | None = None
    model_input: tuple[int, int] | None = None

    @property
    def types(self) -> dict[str, str]:
        """name -> type, in problem order."""
        return {obj.name: obj.type for obj in self.objects}

    @property
    def detected(self) -> list[SceneObject]:
        return [obj for obj in self.objects if not obj.fixed]

    def places(self) -> dict[str, str]:
        """name -> its place in the image in words, for the objects that share a label."""
        return {obj.name: obj.where for obj in self.objects if obj.where}


_ORDINALS = {1: "first", 2: "second", 3: "third", 4: "fourth", 5: "fifth", 6: "sixth"}


def place_words(number: int, count: int, label: str) -> str:
    """The place of the `number`-th of `count` objects of a label, from the left ("" if alone)."""
    if count < 2:
        return ""
    return f"the {_ORDINALS.get(number, f'{number}th')} {label} from the left in the image"


def with_places(objects: list[SceneObject]) -> list[SceneObject]:
    """`objects` with the place words of those that share a label, numbered left to right by box."""
    from dataclasses import replace

    boxed: dict[str, list[tuple[SceneObject, tuple[float, float, float, float]]]] = {}
    for obj in objects:
        if obj.box is not None:
            boxed.setdefault(obj.label, []).append((obj, obj.box))
    places: dict[str, str] = {}
    for label, same in boxed.items():
        ordered = sorted(same, key=lambda pair: ((pair[1][0] + pair[1][2]) / 2, (pair[1][1] + pair[1][3]) / 2))
        for number, (obj, _box) in enumerate(ordered, start=1):
            places[obj.name] = place_words(number, len(ordered), label)
    return [replace(obj, where=places.get(obj.name, obj.where)) for obj in objects]


def _left_to_right(box: LabelledBox) -> tuple[float, float]:
    """Where a box stands in the image: its centre's x, then y (top first)."""
    return ((box.xmin + box.xmax) / 2, (box.ymin + box.ymax) / 2)


def _label_key(label: str) -> str:
    return re.sub(r"[\s\-]+", "_", label.strip().lower())


class ObjectEstimator:
    """Detects the task's objects in the image and adds the fixed ones."""

    def __init__(
        self,
        speaker: Speaker,
        domain: Domain,
        *,
        fixed_locations: tuple[str, ...] = FIXED_LOCATIONS,
        retries: int = 2,
        box_format: str = "normalised",
    ) -> None:
        if box_format not in BOX_FORMATS:
            raise ValueError(f"box_format must be one of {', '.join(BOX_FORMATS)}, got {box_format!r}")
        self.speaker = speaker
        self.domain = domain
        self.fixed_locations = tuple(fixed_locations)
        self.retries = retries
        self.box_format = box_format

    @property
    def templates(self) -> tuple[str, str]:
        """The templates its messages are made from (for the call records)."""
        return ("object_estimator_system", PROMPTS[self.box_format])

    # -- what to detect and what is known -------------------------------------------------------

    def _type(self, knowledge: DomainKnowledge, name: str) -> str | None:
        entry = knowledge.objects.get(name)
        return self.domain.type_name(entry.type) if entry is not None else None

    def robots(self, knowledge: DomainKnowledge, allowed: tuple[str, ...] | None) -> list[str]:
        if allowed is not None:
            return list(dict.fromkeys(allowed))
        return [name for name in knowledge.objects if self._type(knowledge, name) == ROBOT_TYPE]

    def fixed(self, knowledge: DomainKnowledge) -> list[str]:
        return [name for name in self.fixed_locations if self._type(knowledge, name) is not None]

    def labels(self, knowledge: DomainKnowledge) -> dict[str, str]:
        """Detectable labels -> their types: the knowledge's objects that are neither fixed, robots
        nor numbered copies of another object (plate2 is a second plate, not a label)."""
        excluded = set(self.fixed_locations)
        found: dict[str, str] = {}
        for name in knowledge.objects:
            kind = self._type(knowledge, name)
            numbered = _NUMBERED.match(name.lower())
            if kind is None or kind == ROBOT_TYPE or name in excluded:
                continue
            if numbered and numbered.group(1) in {key.lower() for key in knowledge.objects}:
                continue
            found[name] = kind
        return found

    # -- asking ---------------------------------------------------------------------------------

    def prompt(self, knowledge: DomainKnowledge) -> str:
        """The user turn (besides the image): the labels to look for, with the object characteristics."""
        labels = self.labels(knowledge)
        return render(PROMPTS[self.box_format], labels="\n".join(f"- {name}: {knowledge.objects[name].description}" for name in labels))

    def _reader(self, labels: dict[str, str], ignorable: set[str],
                model_input: tuple[int, int]) -> Callable[[str], tuple[list[LabelledBox], list[str], str]]:
        index = names.index(labels)
        ignorable_keys = {name.lower() for name in ignorable}

        def read(text: str) -> tuple[list[LabelledBox], list[str], str]:
            boxes, box_format = read_boxes(text, self.box_format, model_input)
            kept: list[LabelledBox] = []
            ignored: list[str] = []
            unknown: list[str] = []
            for box in boxes:
                key = _label_key(box.label)
                numbered = _NUMBERED.match(key)
                base = names.lookup(index, key) or (names.lookup(index, numbered.group(1)) if numbered else None)
                if base is not None:
                    kept.append(LabelledBox(base, *box.box))
                elif key in ignorable_keys or (numbered and numbered.group(1) in ignorable_keys):
                    ignored.append(box.label)
                else:
                    suggestion = names.closest(key, labels)
                    hint = f" (did you mean '{suggestion}'?)" if suggestion else ""
                    unknown.append(f"- '{box.label}' is not one of the labels{hint}")
            if unknown:
                raise AnswerError(
                    "use only the listed labels:\n" + "\n".join(unknown) + "\nThe labels are: " + ", ".join(labels)
                )
            if not kept:
                raise AnswerError("no object of the list was detected; every scene shows at least one of them")
            return kept, ignored, box_format

        return read

    def _expected(self, model_input: tuple[int, int]) -> str:
        """The retry turn's last sentence: what a correct answer looks like in the format asked for."""
        if self.box_format == "qwen":
            return (f"Answer again with only the JSON list, like {QWEN_FORM}, using only the listed labels and "
                    f"pixel coordinates of the {model_input[0]} x {model_input[1]} image.")
        either = f", or a list like {QWEN_FORM} in pixels" if self.box_format == "auto" else ""
        return (f"Answer again with only the JSON object, like {BOXES_FORM}{either}, using only the listed labels "
                "and boxes normalised to 0..1.")

    def estimate(
        self,
        image_png: bytes,
        knowledge: DomainKnowledge,
        robots: tuple[str, ...] | None,
        ledger: CallLedger,
    ) -> ObjectEstimate:
        labels = self.labels(knowledge)
        robot_names = self.robots(knowledge, robots)
        fixed_names = self.fixed(knowledge)
        fixed_objects = [SceneObject(name, name, ROBOT_TYPE) for name in robot_names] + [
            SceneObject(name, name, self._type(knowledge, name) or "") for name in fixed_names
        ]
        messages = [
            ChatMessage.system(render("object_estimator_system")),
            ChatMessage.user(self.prompt(knowledge), ImagePart(image_png)),
        ]
        every_robot = [name for name in knowledge.objects if self._type(knowledge, name) == ROBOT_TYPE]
        sent = image_size(image_png)
        model_input = qwen_input_size(*sent)
        exchange = converse(
            self.speaker,
            PURPOSE,
            messages,
            self._reader(labels, set(fixed_names) | set(every_robot) | set(robot_names), model_input),
            ledger,
            expected=self._expected(model_input),
            retries=self.retries,
            # a schema would forbid Qwen's native answer: only the normalised form is constrained
            json_schema=BOXES_SCHEMA if self.box_format == "normalised" else None,
            schema_name="detected_objects",
            templates=self.templates,
            answer_format=lambda value: value[2],
        )
        notes = [
            "object estimator: fixed objects with known positions, not detected: "
            + " ".join(obj.name for obj in fixed_objects)
        ]
        shown_input = model_input if self.box_format != "normalised" else None
        if exchange.value is None:
            notes.append(f"object estimator: no usable answer after {exchange.rounds} rounds: "
                         f"{exchange.rejection().reason}")
            return ObjectEstimate(self._ordered(fixed_objects), notes, exchange.error, exchange.answer,
                                  image_size=sent, model_input=shown_input)
        boxes, ignored, box_format = exchange.value
        notes.append(f"object estimator: boxes read as {box_format} (asked for {self.box_format})"
                     + (f", pixels of a {model_input[0]} x {model_input[1]} model input made of the "
                        f"{sent[0]} x {sent[1]} image sent" if box_format == "qwen" else ""))
        if ignored:
            notes.append("object estimator: ignored detections of fixed objects: " + " ".join(ignored))
        detected = self._deduplicate_and_name(boxes, labels, notes)
        notes.append(
            "object estimator: detected "
            + " ".join(f"{obj.name}[{', '.join(f'{v:.3f}' for v in obj.box or ())}]" for obj in detected)
        )
        return ObjectEstimate(self._ordered(fixed_objects + detected), notes, None, exchange.answer, box_format, sent,
                              shown_input)

    @staticmethod
    def _deduplicate_and_name(boxes: list[LabelledBox], labels: dict[str, str], notes: list[str]) -> list[SceneObject]:
        kept: list[LabelledBox] = []
        for box in boxes:
            twin = next((k for k in kept if k.label == box.label and k.iou(box) > DUPLICATE_IOU), None)
            if twin is not None:
                notes.append(f"object estimator: removed a duplicate {box.label} box (IoU {twin.iou(box):.2f} with an earlier one)")
                continue
            kept.append(box)
        objects: list[SceneObject] = []
        for label in dict.fromkeys(box.label for box in kept):  # labels in the order first listed
            same = sorted((b for b in kept if b.label == label), key=_left_to_right)
            for number, box in enumerate(same, start=1):
                name = label if number == 1 else f"{label}{number}"
                objects.append(SceneObject(name, label, labels[label], box.box, place_words(number, len(same), label)))
            if len(same) > 1:
                notes.append(f"object estimator: the {len(same)} {label} boxes are named from left to right in the image")
        return objects

    def _ordered(self, objects: list[SceneObject]) -> list[SceneObject]:
        """Robots first, then by the domain's type order (stable), so the :objects lines group by type."""
        order = {name: position for position, name in enumerate(self.domain.types)}
        return sorted(objects, key=lambda obj: (obj.type != ROBOT_TYPE, order.get(obj.type, len(order))))
