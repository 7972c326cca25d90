"""The first, cheap gate for untrusted problem text: is it text, and is it small enough?

A model (or a file) can hand us megabytes of output or binary junk. These checks run before any
parsing, in time linear in the size at worst, and turn such input into one `too_large` or
`not_text` issue instead of a slow parse or a decoding exception.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from vilain_tamp.contract.issues import Issue
from vilain_tamp.errors import InputError
from vilain_tamp.symbolic import issues as kinds

MAX_PROBLEM_BYTES = 1_000_000

# C0 controls other than tab, newline, vertical tab, form feed and carriage return; DEL; lone
# surrogates (they cannot come from valid UTF-8). Any of these means the data is not PDDL text.
_NOT_TEXT = re.compile(r"[\x00-\x08\x0e-\x1f\x7f\ud800-\udfff]")


@dataclass
class GuardResult:
    """The decoded text when it passed, otherwise the issue that stopped it."""

    text: str | None
    issues: list[Issue] = field(default_factory=list)


def _too_large(size: int, limit: int, what: str) -> GuardResult:
    return GuardResult(
        None,
        [
            Issue(
                kinds.TOO_LARGE,
                f"the {what} is {size:,} bytes or more, larger than the limit of {limit:,} bytes; "
                "a problem or plan for this domain needs a few kilobytes",
                None,
                None,
            )
        ],
    )


def check_text(data: object, limit: int = MAX_PROBLEM_BYTES, what: str = "problem text") -> GuardResult:
    """Accept `str` or UTF-8 `bytes` of at most `limit` bytes that contain no control junk."""
    if isinstance(data, (bytes, bytearray, memoryview)):
        raw = bytes(data)
        if len(raw) > limit:
            return _too_large(len(raw), limit, what)
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as error:
            before = raw[: error.start].decode("utf-8", errors="replace")
            line = before.count("\n") + 1
            column = len(before) - (before.rfind("\n") + 1) + 1
            return GuardResult(
                None,
                [
                    Issue(
                        kinds.NOT_TEXT,
                        f"the data is not UTF-8 text: byte 0x{raw[error.start]:02x} at offset {error.start} "
                        "cannot be decoded; a PDDL problem is plain text",
                        line,
                        column,
                    )
                ],
            )
    elif isinstance(data, str):
        text = data
        if len(text) > limit:  # a character is at least one byte: no need to encode
            return _too_large(len(text), limit, what)
        if len(text) * 4 > limit:
            size = len(text.encode("utf-8", errors="surrogatepass"))
            if size > limit:
                return _too_large(size, limit, what)
    else:
        return GuardResult(
            None,
            [Issue(kinds.NOT_TEXT, f"expected {what}, got a value of type {type(data).__name__}")],
        )
    if text.startswith("\ufeff"):  # a byte-order mark is an encoding artefact, not content
        text = text[1:]
    junk = _NOT_TEXT.search(text)
    if junk is not None:
        before = text[: junk.start()]
        line = before.count("\n") + 1
        column = junk.start() - (before.rfind("\n") + 1) + 1
        return GuardResult(
            None,
            [
                Issue(
                    kinds.NOT_TEXT,
                    f"the data contains the control character U+{ord(junk.group()):04X}, so it is binary "
                    "data, not a PDDL problem",
                    line,
                    column,
                    repr(junk.group()),
                )
            ],
        )
    return GuardResult(text)


def read_limited(path: str | Path, limit: int = MAX_PROBLEM_BYTES) -> bytes:
    """Read at most `limit + 1` bytes of a file (enough for `check_text` to say too_large).

    Raises `InputError` when the file cannot be read at all: that is a usage error, not a
    problem with the problem.
    """
    file = Path(path)
    try:
        with file.open("rb") as handle:
            return handle.read(limit + 1)
    except IsADirectoryError:
        raise InputError("is a directory, not a problem file", where=str(file)) from None
    except OSError as error:
        raise InputError(f"cannot read file: {error.strerror or error}", where=str(file)) from None
