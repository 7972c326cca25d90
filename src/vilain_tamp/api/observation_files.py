"""A scene's camera observation written to files, as `vilain-tamp render` writes it: the PNG
image and, if asked, the visible objects' boxes as JSON."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

from vilain_tamp.errors import InputError
from vilain_tamp.world.gl import RenderingUnavailable  # re-exported: what a caller catches (exit 3 in the CLI)

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.api.inputs import SceneLike

__all__ = ["RenderingUnavailable", "WrittenObservation", "render_to_files"]


@dataclass(frozen=True)
class WrittenObservation:
    """What `render_to_files` wrote: the image (its size in pixels), and the boxes file if asked."""

    image: Path
    boxes: Path | None
    size: tuple[int, int]
    box_count: int


def _output_file(path: str | Path) -> Path:
    """`path` as a file to write, refused before any rendering when it cannot be one."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path}: is a directory, not a file name")
    if path.parent != Path("") and not path.parent.is_dir():
        raise InputError(f"{path}: the folder {path.parent} does not exist")
    return path


def render_to_files(scene: SceneLike, image: str | Path, *, boxes: str | Path | None = None,
                    size: Sequence[int] = (1280, 720), annotate: bool = False) -> WrittenObservation:
    """Render a scene's initial state from the front camera into a PNG at `image`, and its
    ground-truth boxes ([[label, [xmin, ymin, xmax, ymax]], ...], normalised) into `boxes`.

    The output names are checked before the scene is read; a file that cannot be written is an
    `InputError`. Raises `RenderingUnavailable` when no offscreen OpenGL library can be loaded.
    """
    from vilain_tamp.api.inputs import render

    image_path = _output_file(image)
    boxes_path = _output_file(boxes) if boxes is not None else None
    frame = render(scene, size=size, annotate=annotate)
    from vilain_tamp.world.camera import save_boxes, save_png

    try:
        save_png(frame.rgb, image_path)
        if boxes_path is not None:
            save_boxes(frame.boxes, boxes_path)
    except OSError as error:
        raise InputError(f"cannot write output: {error}") from None
    return WrittenObservation(image_path, boxes_path, (frame.size[0], frame.size[1]), len(frame.boxes))
