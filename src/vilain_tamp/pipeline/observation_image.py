"""What a model is shown of the scene: the authors' photo kept with a problem, or the rendered scene.

`--observation photo` (the default where a problem has a photo: an imported problem's) shows the
photo itself, its bytes as the authors took it; `render` (the default otherwise) the front
camera's image of the scene file. The photo is sent at its resolution unless it is larger than a
request may carry (`MAX_IMAGE_BYTES`), when it is scaled down, and the record says so
(`ShownImage.source`, the episode record's `observation`: perception/observation.py). With the image go the fixed objects'
boxes on it (the authors' own for a photo, the rendering's for the scene), which the authors'
prompting style shows the model.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from vilain_tamp.contract.episode import EpisodeSpec
from vilain_tamp.errors import InputError
from vilain_tamp.perception.observation import ImageSource

OBSERVATIONS = ("photo", "render")
#: OpenAI's limit on one image of a request (its vision guide: "up to 20MB per image")
MAX_IMAGE_BYTES = 20 << 20
Box = tuple[float, float, float, float]


@dataclass(frozen=True)
class ShownImage:
    """The image a model is shown, where it came from and how it was changed on the way (`source`,
    what the episode record keeps), and the fixed objects' boxes on it."""

    data: bytes
    source: ImageSource
    fixed_boxes: tuple[tuple[str, Box], ...] = ()


def check_observation(observation: str | None) -> None:
    if observation is not None and observation not in OBSERVATIONS:
        raise InputError(f"unknown observation '{observation}' (observations: {', '.join(OBSERVATIONS)})")


def shown_image(spec: EpisodeSpec, observation: str | None, given: bytes | None = None,
                given_source: str = "given") -> ShownImage:
    """The image for `spec` as `observation` asks (None: the photo where there is one, else the render);
    `given` is an image the caller made (`given_source`: "render" if it rendered the scene, else "given"),
    shown in place of a render."""
    from vilain_tamp.interpreter.vilain.answers.boxes import image_size

    check_observation(observation)
    if observation == "photo" and spec.photo is None:
        raise InputError("--observation photo: this problem has no photo kept with it (only imported problems of "
                         "the authors' dataset do); use --observation render")
    if spec.photo is not None and observation in (None, "photo"):
        path = Path(spec.photo.path)
        try:
            data = path.read_bytes()
        except OSError as error:
            raise InputError(f"cannot read the problem's photo: {error.strerror or error}", where=str(path)) from None
        size = image_size(data)
        sent, resized = _within_limits(data, size)
        source = ImageSource.of(sent, "photo", image_size(sent), file=str(path), original_size=size, resized=resized)
        return ShownImage(sent, source, spec.photo.fixed_boxes)
    if given is not None and given_source != "render":
        return ShownImage(given, ImageSource.of(given, "given", image_size(given)))
    # the scene's render (the caller's, when it made one: the same bytes), with the fixed objects' boxes
    data, boxes = render_with_boxes(spec.scene)
    items = set(spec.scene.item_names)
    fixed = tuple((name, tuple(float(v) for v in box)) for name, box in boxes if name not in items)
    return ShownImage(data, ImageSource.of(data, "render", image_size(data)), fixed)  # type: ignore[arg-type]  # 4 values a box


def _within_limits(data: bytes, size: tuple[int, int]) -> tuple[bytes, str]:
    """The image as it may be sent: itself, or halved until it fits a request, and why."""
    if len(data) <= MAX_IMAGE_BYTES:
        return data, ""
    from PIL import Image

    with Image.open(io.BytesIO(data)) as image:
        picture = image.convert("RGB")
    width, height = size
    out = data
    while len(out) > MAX_IMAGE_BYTES and min(width, height) > 16:
        width, height = width // 2, height // 2
        buffer = io.BytesIO()
        picture.resize((width, height), Image.Resampling.LANCZOS).save(buffer, format="PNG")
        out = buffer.getvalue()
    return out, (f"{len(data):,} bytes is more than a request's image may be ({MAX_IMAGE_BYTES:,}): scaled to "
                 f"{width} x {height}")


def render_with_boxes(scene: Any) -> tuple[bytes, list[tuple[str, list[float]]]]:
    """The front camera's image of a scene as PNG bytes, and the visible objects' boxes in it (the
    last few scenes' kept, so a caller's render and the boxes shown with it cost one render)."""
    data, boxes = _rendered(scene)
    return data, [(name, list(box)) for name, box in boxes]


@lru_cache(maxsize=4)
def _rendered(scene: Any) -> tuple[bytes, tuple[tuple[str, tuple[float, ...]], ...]]:
    from PIL import Image

    from vilain_tamp.world.camera import render
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.state import initial_state

    model = build_model(scene)
    frame = render(model, initial_state(model, scene))
    buffer = io.BytesIO()
    Image.fromarray(frame.rgb).save(buffer, format="PNG")
    return buffer.getvalue(), tuple((str(name), tuple(float(v) for v in box)) for name, box in frame.boxes)
