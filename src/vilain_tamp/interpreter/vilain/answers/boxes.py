"""Reading detected objects from a model's answer: labelled boxes, normalised to the image.

Two forms are read. The project's: `{"objects": [{"label", "box"}, ...]}` with boxes normalised
to 0..1. Qwen2.5-VL's native grounding answer (the paper's detector): `[{"bbox_2d": [x1, y1, x2,
y2], "label": ...}, ...]` in absolute pixels of the image as the model received it, which is the
image resized by Qwen's processor to sides that are multiples of 28 (`qwen_input_size`); those are
divided by that size. `read_boxes` takes either or, for `auto`, whichever the answer is, and says
which it read. Every entry is checked and every bad entry is named in one `AnswerError`, so one
more turn can fix them all.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from typing import Any, Callable

from vilain_tamp.errors import InputError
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
    def normalised(label: str, box: list, values: tuple[float, ...]) -> str | tuple[float, ...]:
        if not all(0.0 <= v <= 1.0 for v in values):
            return (f"box {box} is not normalised; divide pixel coordinates by the image width and height so every "
                    "value is between 0 and 1")
        return values

    return _checked(data, "box", "[xmin, ymin, xmax, ymax]", normalised)


def _checked(data: list, key: str, order: str,
             scaled: Callable[[str, list, tuple[float, ...]], str | tuple[float, ...]]) -> list[LabelledBox]:
    """The entries `{"label", key}` of `data` as boxes; every bad one named in one AnswerError.

    `scaled` takes an entry's four numbers to normalised ones, or says why it cannot."""
    boxes: list[LabelledBox] = []
    problems: list[str] = []
    for position, entry in enumerate(data, start=1):
        where = f"entry {position}"
        if not isinstance(entry, dict) or set(entry) != {"label", key}:
            keys = sorted(entry) if isinstance(entry, dict) else type(entry).__name__
            problems.append(f"{where} must be an object with exactly the keys \"label\" and \"{key}\", it has {keys}")
            continue
        label, box = entry["label"], entry[key]
        if not isinstance(label, str) or not label.strip():
            problems.append(f"{where}: \"label\" must be a non-empty string")
            continue
        named = f"{where} ({shorten(label, 30)})"
        if not isinstance(box, list) or len(box) != 4 or not all(_number(v) for v in box):
            problems.append(f"{named}: \"{key}\" must be four numbers {order}")
            continue
        values = scaled(label, box, tuple(float(v) for v in box))
        if isinstance(values, str):
            problems.append(f"{named}: {values}")
            continue
        xmin, ymin, xmax, ymax = values
        if not (xmin < xmax and ymin < ymax):
            problems.append(f"{named}: {key} {box} needs xmin < xmax and ymin < ymax")
            continue
        boxes.append(LabelledBox(label.strip(), xmin, ymin, xmax, ymax))
    if problems:
        raise AnswerError("the detected objects are not well formed:\n" + "\n".join(f"- {p}" for p in problems))
    return boxes


# -- Qwen2.5-VL's native answer ----------------------------------------------------------------------
BOX_FORMATS = ("normalised", "qwen", "auto")
QWEN_FORM = '[{"bbox_2d": [128, 402, 371, 575], "label": "plate"}, ...]'
#: Qwen2.5-VL's image processor: sides rounded to multiples of 28 (patch 14 x merge 2), the pixel
#: count kept within [56 * 56, 16384 * 28 * 28] (`smart_resize` in Qwen's qwen_vl_utils and the
#: model's preprocessor_config.json: min_pixels 3136, max_pixels 12845056). Its `bbox_2d` answers
#: are absolute pixels of that resized input (Qwen2.5-VL technical report, grounding section).
QWEN_FACTOR = 28
QWEN_MIN_PIXELS = 56 * 56
QWEN_MAX_PIXELS = 16384 * 28 * 28


def image_size(data: bytes) -> tuple[int, int]:
    """(width, height) in pixels of an encoded image, read from its header (PIL does not decode the
    pixels for it): what a Qwen answer's pixels and the authors' pixel boxes refer to. InputError
    when it is not an image."""
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(io.BytesIO(data)) as image:
            width, height = image.size
    except (UnidentifiedImageError, OSError, ValueError) as error:
        raise InputError(f"the observation image cannot be read: {error}") from None
    return int(width), int(height)


def qwen_input_size(width: int, height: int, *, min_pixels: int = QWEN_MIN_PIXELS,
                    max_pixels: int = QWEN_MAX_PIXELS) -> tuple[int, int]:
    """(width, height) of the input Qwen2.5-VL's processor makes of an image of `width` x `height`:
    the aspect kept, each side a multiple of 28, the area within the pixel limits."""
    if width < 1 or height < 1:
        raise ValueError(f"an image of {width} x {height} pixels")
    f = QWEN_FACTOR
    w, h = max(f, round(width / f) * f), max(f, round(height / f) * f)
    if w * h > max_pixels:
        beta = math.sqrt(width * height / max_pixels)
        w, h = max(f, math.floor(width / beta / f) * f), max(f, math.floor(height / beta / f) * f)
    elif w * h < min_pixels:
        beta = math.sqrt(min_pixels / (width * height))
        w, h = math.ceil(width * beta / f) * f, math.ceil(height * beta / f) * f
    return w, h


def parse_qwen_boxes(text: str, input_size: tuple[int, int]) -> list[LabelledBox]:
    """Boxes from Qwen's `[{"bbox_2d": [x1, y1, x2, y2], "label": ...}, ...]`, pixels of an input of
    `input_size` = (width, height), normalised by it."""
    width, height = input_size
    data = parse_json(text)
    if isinstance(data, dict) and "bbox_2d" in data:
        data = [data]  # a single detection
    if not isinstance(data, list):
        raise AnswerError(f"expected a JSON list of detections, like {QWEN_FORM}")
    if len(data) > MAX_BOXES:
        raise AnswerError(f"the answer lists {len(data)} objects; a kitchen scene holds a handful")
    def in_pixels(label: str, box: list, values: tuple[float, ...]) -> str | tuple[float, ...]:
        x1, y1, x2, y2 = values
        if not (0 <= x1 <= width and 0 <= x2 <= width and 0 <= y1 <= height and 0 <= y2 <= height):
            return f"bbox_2d {box} lies outside the {width} x {height} pixels of the image"
        return (x1 / width, y1 / height, x2 / width, y2 / height)

    return _checked(data, "bbox_2d", "[x1, y1, x2, y2]", in_pixels)


def answer_box_format(text: str) -> str:
    """"qwen" when the answer is Qwen's list of `bbox_2d` entries, else "normalised" (whose reader
    then says what is wrong with it)."""
    try:
        data = parse_json(text)
    except AnswerError:
        return "normalised"
    entries = [data] if isinstance(data, dict) else data if isinstance(data, list) else []
    first = entries[0] if entries and isinstance(entries[0], dict) else {}
    return "qwen" if "bbox_2d" in first else "normalised"


def read_boxes(text: str, box_format: str, input_size: tuple[int, int] | None) -> tuple[list[LabelledBox], str]:
    """The boxes of an answer in `box_format` (normalised, qwen, or auto: either), and the format read.

    `input_size` is the (width, height) a Qwen answer's pixels refer to."""
    if box_format not in BOX_FORMATS:
        raise ValueError(f"box format must be one of {', '.join(BOX_FORMATS)}, got {box_format!r}")
    chosen = answer_box_format(text) if box_format == "auto" else box_format
    if chosen == "qwen":
        if input_size is None:
            raise ValueError("a Qwen answer's pixels need the size of the image the model received")
        return parse_qwen_boxes(text, input_size), chosen
    return parse_boxes(text), chosen
