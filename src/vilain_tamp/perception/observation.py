"""What the interpreter is shown of the scene (the paper's observation S), and where its image came from.

An `Observation` is the image a proposer looks at, the scene description the rules interpreter
reads instead (a model-driven interpreter must not), the arms a task may use, and the image's
`ImageSource`: the problem's photo, the front camera's render of the scene file, or an image the
caller gave, with its file, digest, size and why it was scaled down. The source is what an
episode record keeps of the observation (its `observation` field); `ImageSource.to_dict` and
`from_dict` are the only places it is a dict, and reading is strict: a malformed field of a
record file is a ValueError that names it and says what was expected.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from vilain_tamp.world.scene.types import Scene

__all__ = ["IMAGE_SOURCES", "ImageSource", "Observation"]

#: photo: the problem's photo kept with it; render: the front camera's image of the scene file;
#: given: an image the caller passed
IMAGE_SOURCES = ("photo", "render", "given")
_FIELDS = ("source", "file", "sha256", "bytes", "size", "original_size", "resized")
_SHA256 = re.compile(r"[0-9a-f]{64}")


@dataclass(frozen=True)
class ImageSource:
    """Where the image shown came from (`kind`, one of IMAGE_SOURCES; `file` for a photo), the
    bytes sent (their SHA-256 and count), its size as sent and before, and why it was scaled
    down ("" when it was sent as it is)."""

    kind: str
    sha256: str
    byte_count: int
    size: tuple[int, int]  # (width, height) in pixels, as sent
    original_size: tuple[int, int]
    file: str | None = None
    resized: str = ""

    @staticmethod
    def of(data: bytes, kind: str, size: tuple[int, int], *, file: str | None = None,
           original_size: tuple[int, int] | None = None, resized: str = "") -> "ImageSource":
        """The source record of the image `data` (sent at `size`; `original_size` before resizing)."""
        return ImageSource(kind, hashlib.sha256(data).hexdigest(), len(data), size, original_size or size, file,
                           resized)

    def to_dict(self) -> dict[str, Any]:
        """The record file's form (the episode schema's `observation`)."""
        return {"source": self.kind, "file": self.file, "sha256": self.sha256, "bytes": self.byte_count,
                "size": list(self.size), "original_size": list(self.original_size), "resized": self.resized or None}

    @staticmethod
    def from_dict(data: object) -> "ImageSource":
        """A source read back from a record file, strictly; ValueError naming the malformed field."""
        if not isinstance(data, dict):
            raise ValueError(f"observation: expected an object, got {type(data).__name__}")
        unknown = sorted(set(data) - set(_FIELDS))
        missing = [name for name in _FIELDS if name not in data]
        if unknown or missing:
            said = [f"unknown field {unknown[0]!r}"] if unknown else []
            said += [f"missing field {missing[0]!r}"] if missing else []
            raise ValueError(f"observation: {' and '.join(said)}")
        kind, file, digest, count, resized = (data[k] for k in ("source", "file", "sha256", "bytes", "resized"))
        if kind not in IMAGE_SOURCES:
            raise ValueError(f"observation.source: expected one of {', '.join(IMAGE_SOURCES)}, got {kind!r}")
        if file is not None and not isinstance(file, str):
            raise ValueError(f"observation.file: expected a path or null, got {file!r}")
        if not isinstance(digest, str) or not _SHA256.fullmatch(digest):
            raise ValueError(f"observation.sha256: expected 64 lower-case hex digits, got {digest!r}")
        if not _is_int(count) or count < 1:
            raise ValueError(f"observation.bytes: expected a positive integer, got {count!r}")
        if resized is not None and not isinstance(resized, str):
            raise ValueError(f"observation.resized: expected why it was scaled down, or null, got {resized!r}")
        return ImageSource(kind, digest, count, _size(data["size"], "size"), _size(data["original_size"], "original_size"),
                           file, resized or "")


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _size(value: object, name: str) -> tuple[int, int]:
    if not isinstance(value, list) or len(value) != 2 or not all(_is_int(v) and v > 0 for v in value):
        raise ValueError(f"observation.{name}: expected [width, height] in pixels, got {value!r}")
    return value[0], value[1]


@dataclass(frozen=True)
class Observation:
    """What the interpreter is shown of the scene.

    `image_png` is the camera image (or the problem's photo); `source` says which, for the record
    (None when no image was made for a model). `scene` is the description the image shows: the
    rules interpreter reads it; a model-driven interpreter must not (it looks at the image).
    `robots` restricts the arms a task may use (None = all).
    """

    image_png: bytes | None = None
    scene: Scene | None = None
    robots: tuple[str, ...] | None = None
    source: ImageSource | None = None
