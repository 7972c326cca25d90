"""Reading detected objects from a model's answer: labelled boxes normalised to the image.

The object estimator asks for `{"objects": [{"label", "box"}, ...]}`; every entry is checked
and every bad entry is named in one `AnswerError`, so one more turn can fix them all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from vilain_tamp.interpreter.vilain.answers.text import AnswerError, parse_json
from vilain_tamp.symbolic.issues import shorten

MAX_BOXES = 100


def _number(value: Any) -> bool:
    """A finite JSON number (an integer too large for a float is not one: math.isfinite overflows)."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


@dataclass(frozen=True)
class LabelledBox:
    """A detection as the model wrote it: a label and a box normalised to 0..1 (x right, y down)."""

    label: str
    xmin: float
    ymin: float
    xmax: float
    ymax: float

    @property
    def box(self) -> tuple[float, float, float, float]:
        return (self.xmin, self.ymin, self.xmax, self.ymax)

    @property
    def area(self) -> float:
        return max(0.0, self.xmax - self.xmin) * max(0.0, self.ymax - self.ymin)

    def iou(self, other: "LabelledBox") -> float:
        """Intersection over union of the two boxes."""
        width = min(self.xmax, other.xmax) - max(self.xmin, other.xmin)
        height = min(self.ymax, other.ymax) - max(self.ymin, other.ymin)
        if width <= 0 or height <= 0:
            return 0.0
        overlap = width * height
        return overlap / (self.area + other.area - overlap)


BOXES_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {
        "objects": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "label": {"type": "string"},
                    "box": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
                },
                "required": ["label", "box"],
                "additionalProperties": False,
            },
        }
    },
    "required": ["objects"],
    "additionalProperties": False,
}

BOXES_FORM = '{"objects": [{"label": "plate", "box": [0.10, 0.42, 0.31, 0.60]}, ...]}'


def parse_boxes(text: str) -> list[LabelledBox]:
    """Boxes from `{"objects": [{"label", "box"}, ...]}` (a bare list of the same entries is accepted)."""
    data = parse_json(text)
    if isinstance(data, dict):
        extra = sorted(set(data) - {"objects"})
        if extra or "objects" not in data:
            raise AnswerError(f"expected a JSON object with the single key \"objects\", like {BOXES_FORM}; got keys {sorted(data)}")
        data = data["objects"]
    if not isinstance(data, list):
        raise AnswerError(f"expected a list of detected objects, like {BOXES_FORM}")
    if len(data) > MAX_BOXES:
        raise AnswerError(f"the answer lists {len(data)} objects; a kitchen scene holds a handful")
    boxes: list[LabelledBox] = []
    problems: list[str] = []
    for position, entry in enumerate(data, start=1):
        where = f"entry {position}"
        if not isinstance(entry, dict):
            problems.append(f"{where} is not an object with \"label\" and \"box\"")
            continue
        if set(entry) != {"label", "box"}:
            problems.append(f"{where} must have exactly the keys \"label\" and \"box\", it has {sorted(entry)}")
            continue
        label, box = entry["label"], entry["box"]
        if not isinstance(label, str) or not label.strip():
            problems.append(f"{where}: \"label\" must be a non-empty string")
            continue
        if not isinstance(box, list) or len(box) != 4 or not all(_number(v) for v in box):
            problems.append(f"{where} ({shorten(label, 30)}): \"box\" must be four numbers [xmin, ymin, xmax, ymax]")
            continue
        xmin, ymin, xmax, ymax = (float(v) for v in box)
        if not all(0.0 <= v <= 1.0 for v in (xmin, ymin, xmax, ymax)):
            problems.append(
                f"{where} ({shorten(label, 30)}): box {box} is not normalised; divide pixel coordinates by the "
                "image width and height so every value is between 0 and 1"
            )
            continue
        if not (xmin < xmax and ymin < ymax):
            problems.append(f"{where} ({shorten(label, 30)}): box {box} needs xmin < xmax and ymin < ymax")
            continue
        boxes.append(LabelledBox(label.strip(), xmin, ymin, xmax, ymax))
    if problems:
        raise AnswerError("the detected objects are not well formed:\n" + "\n".join(f"- {p}" for p in problems))
    return boxes
