"""The authors' photo of a problem: its size from the file's header, and a checked copy of it.

The photo (`observations/problemN.png|jpg`) is untrusted like every file of the layout: it is not
decoded, only its header is read (a PNG's IHDR chunk, a JPEG's start-of-frame segment), and it
must be what its name says, of a sane size. Its size in pixels is what turns the authors'
normalised boxes into pixels (sizes.py); the file itself is copied into the imported
problem's folder as `observation.png` (or `.jpg`) for a model to see.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from vilain_tamp.curation.importer.layout import FileRefused
from vilain_tamp.curation.importer.report import ImportIssue

MAX_PHOTO_BYTES = 64 << 20  # the authors' 1920 x 1080 PNGs are about 3 MiB
MAX_SIDE = 20_000
_PNG = b"\x89PNG\r\n\x1a\n"
_HEADER_BYTES = 1 << 20  # where a JPEG's frame header must start
#: start-of-frame markers (baseline, progressive, lossless, ...); C4, C8 and CC are not frames
_SOF = {0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7, 0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF}
_STANDALONE = {0x01, *range(0xD0, 0xD8)}  # markers without a length


def photo_format(rel: str) -> str:
    """"png" or "jpeg", from the file's name."""
    return "png" if rel.lower().endswith(".png") else "jpeg"


def _refuse(rel: str, message: str) -> FileRefused:
    return FileRefused(ImportIssue(rel, "bad_photo", message))


def _jpeg_size(rel: str, data: bytes) -> tuple[int, int]:
    i = 2
    while i + 4 <= len(data):
        if data[i] != 0xFF:
            raise _refuse(rel, f"a JPEG whose segment at byte {i} does not start with a marker (0xFF)")
        marker = data[i + 1]
        if marker == 0xFF:  # fill byte
            i += 1
            continue
        if marker in _STANDALONE:
            i += 2
            continue
        if marker in (0xD9, 0xDA):  # end of image, start of scan: no frame header before it
            break
        length = int.from_bytes(data[i + 2:i + 4], "big")
        if length < 2:
            raise _refuse(rel, f"a JPEG segment at byte {i} with a length of {length}")
        if marker in _SOF:
            if i + 9 > len(data):
                break
            return int.from_bytes(data[i + 7:i + 9], "big"), int.from_bytes(data[i + 5:i + 7], "big")
        i += 2 + length
    raise _refuse(rel, "a JPEG without a frame header (start-of-frame segment) in its first MiB: its size is unknown")


def photo_size(root: Path, rel: str) -> tuple[int, int]:
    """(width, height) in pixels of the photo `rel`, from its header; FileRefused says what is wrong."""
    path = root / rel
    try:
        size = path.stat().st_size
        if size > MAX_PHOTO_BYTES:
            raise _refuse(rel, f"{size} bytes; a photo of this layout is a few MiB (at most {MAX_PHOTO_BYTES} accepted)")
        with path.open("rb") as handle:
            data = handle.read(_HEADER_BYTES)
    except OSError as error:
        raise FileRefused(ImportIssue(rel, "unreadable", f"cannot read the file: {error.strerror or error}")) from None
    kind = "png" if data.startswith(_PNG) else "jpeg" if data.startswith(b"\xff\xd8") else None
    if kind is None:
        raise _refuse(rel, f"neither a PNG nor a JPEG (it starts with {data[:8].hex(' ') or 'nothing'})")
    if kind != photo_format(rel):
        raise _refuse(rel, f"its name says {photo_format(rel).upper()}, but it is a {kind.upper()}")
    if kind == "png":
        if len(data) < 24 or data[12:16] != b"IHDR":
            raise _refuse(rel, "a PNG without its IHDR chunk first: its size is unknown")
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    else:
        width, height = _jpeg_size(rel, data)
    if not (16 <= width <= MAX_SIDE and 16 <= height <= MAX_SIDE):
        raise _refuse(rel, f"{width} x {height} pixels; expected 16 to {MAX_SIDE} pixels a side")
    return width, height


def photo_name(rel: str) -> str:
    """The file name the photo gets in the imported problem's folder."""
    return "observation.png" if photo_format(rel) == "png" else "observation.jpg"


def copy_photo(root: Path, rel: str, directory: Path) -> str:
    """Copy the photo into `directory`; its new name."""
    name = photo_name(rel)
    shutil.copyfile(root / rel, directory / name, follow_symlinks=False)
    return name


def usable_photo_size(root: Path, rel: str | None, warnings: list[ImportIssue]) -> tuple[int, int] | None:
    """The photo's size, or None when there is none or it cannot be used (a warning then says why)."""
    if rel is None:
        return None
    try:
        return photo_size(root, rel)
    except FileRefused as refused:
        issue = refused.issue
        warnings.append(ImportIssue(issue.file, issue.kind, issue.message + "; the photo is not kept, and its boxes are "
                                    "read as from a 16:9 photo"))
        return None
