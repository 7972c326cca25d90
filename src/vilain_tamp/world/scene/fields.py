"""Typed access to the fields of untrusted JSON that says exactly where a value is wrong.

Every accessor checks one kind of value (an object with known keys, a name, a number in a
range, a size, a pose, a colour) and raises a `SceneError` naming the JSON path of the field,
what was wrong and what was expected, so a person can fix a scene file from the message alone.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any, Iterable, Mapping, Sequence

from vilain_tamp.world.scene.types import Pose, SceneError

MAX_EXTENT = 5.0  # metres: no object of a kitchen scene is larger along any axis
#: metres: the smallest extent of any size. MuJoCo refuses a free body whose inertia falls below
#: mjMINVAL (1e-15): measured with MuJoCo 4.1, a lone cube, sphere, cylinder or capsule item fails
#: below 0.36-0.45 mm full extent; 1 mm keeps a factor of two (ten in inertia), stays far above the
#: collision checker's 0.01 mm tolerance, and is thinner than any real object (the knife's blade is 2.5 mm).
MIN_EXTENT = 0.001
MAX_COORDINATE = 10.0  # metres from the workspace origin: the kitchen's bounds, for positions and centres
MAX_YAW = 4 * math.pi  # radians: two turns either way is the most a file needs to say
MAX_OFFSET = 1.0  # metres: a part lies within 1 m of its item's centre
#: an integer literal longer than this cannot be a float (10**309 > 1.8e308) and, past Python's
#: int_max_str_digits (4300), makes json.loads fail without a path: `io` keeps it as a marker
MAX_INT_DIGITS = 309
_NAME = re.compile(r"[a-z][a-z0-9_]{0,47}")  # matched whole (fullmatch): no trailing newline slips through


class TooLongInteger:
    """An integer literal too long to be a number of a scene, kept by `io.load` in place of the
    int that json.loads would fail (or take seconds) to build, so the reader can name its JSON path."""

    def __init__(self, digits: int) -> None:
        self.digits = digits

    def __repr__(self) -> str:
        return f"<an integer of {self.digits} digits>"


def json_int(text: str) -> int | TooLongInteger:
    """The `parse_int` hook of json.loads: an int, or a marker when the literal is too long to be one."""
    digits = len(text.lstrip("-"))
    return TooLongInteger(digits) if digits > MAX_INT_DIGITS else int(text)


def as_finite(value: Any) -> float | None:
    """The value as a float if it is a JSON number that a float holds finitely, else None (booleans,
    strings, NaN, infinities, integers beyond the float range, markers are not numbers here)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        number = float(value)
    except OverflowError:  # an int beyond 1.8e308
        return None
    return number if math.isfinite(number) else None


class FieldReader:
    """Typed accessors that raise SceneError with the JSON path of the offending field."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, path: str, message: str) -> SceneError:
        return SceneError(message, path=path, source=self.source)

    def obj(self, value: Any, path: str, required: Iterable[str], optional: Iterable[str]) -> dict:
        if not isinstance(value, Mapping):
            raise self.fail(path, f"expected an object, got {show_value(value)}")
        required, optional = list(required), list(optional)
        allowed = required + optional
        for key in value:
            if key not in allowed:
                raise self.fail(join_path(path, str(key)), f"unknown field (expected one of {', '.join(allowed)})")
        for key in required:
            if key not in value:
                raise self.fail(join_path(path, key), "missing required field")
        return dict(value)

    def name(self, value: Any, path: str) -> str:
        if not isinstance(value, str) or not _NAME.fullmatch(value):
            raise self.fail(
                path, f"expected a name of lower-case letters, digits and '_' starting with a letter, got {show_value(value)}"
            )
        return value

    def text(self, value: Any, path: str) -> str:
        if not isinstance(value, str):
            raise self.fail(path, f"expected a string, got {show_value(value)}")
        return value

    def choice(self, value: Any, path: str, options: Sequence[str]) -> str:
        if not isinstance(value, str) or value not in options:
            raise self.fail(path, f"expected one of {', '.join(options)}, got {show_value(value)}")
        return value

    def number(self, value: Any, path: str, *, low: float | None = None, high: float | None = None) -> float:
        number = as_finite(value)
        if number is None:
            raise self.fail(path, f"expected a finite number, got {show_value(value)}")
        if (low is not None and number < low) or (high is not None and number > high):
            raise self.fail(path, f"expected a number in [{low}, {high}], got {show_value(value)}")
        return number

    def numbers(
        self,
        value: Any,
        path: str,
        count: int | tuple[int, ...],
        what: str = "numbers",
        *,
        positive: bool = False,
        low: float | None = None,
        high: float | None = None,
    ) -> tuple[float, ...]:
        counts = (count,) if isinstance(count, int) else count
        expected = " or ".join(str(c) for c in counts) + (" positive " if positive else " ") + what
        if low is not None or high is not None:
            expected += f" in [{low}, {high}]"
        numbers = [as_finite(v) for v in value] if isinstance(value, list) and len(value) in counts else [None]
        checked: list[float] = []
        for v in numbers:
            if v is None or (positive and v <= 0) or (low is not None and v < low) or (high is not None and v > high):
                raise self.fail(path, f"expected {expected}, got {show_value(value)}")
            checked.append(v)
        return tuple(checked)

    def rgba(self, value: Any, path: str) -> tuple[float, float, float, float]:
        rgba = self.numbers(value, path, (3, 4), "colour components", low=0.0, high=1.0)
        if len(rgba) == 3:
            red, green, blue = rgba
            return red, green, blue, 1.0
        red, green, blue, alpha = rgba
        return red, green, blue, alpha

    def size(self, value: Any, path: str) -> tuple[float, float, float]:
        size = self.numbers(value, path, 3, "numbers (full extents x, y, z in metres)", positive=True)
        if max(size) > MAX_EXTENT:
            raise self.fail(path, f"expected extents of at most {MAX_EXTENT} m, got {show_value(value)}")
        if min(size) < MIN_EXTENT:
            raise self.fail(
                path, f"expected extents of at least {MIN_EXTENT} m (MuJoCo refuses thinner bodies), got {show_value(value)}"
            )
        return triple(size)

    def pose(self, value: Any, path: str) -> Pose:
        data = self.obj(value, path, ["xyz"], ["yaw"])
        xyz = self.numbers(data["xyz"], join_path(path, "xyz"), 3, low=-MAX_COORDINATE, high=MAX_COORDINATE)
        yaw = self.number(data.get("yaw", 0.0), join_path(path, "yaw"), low=-MAX_YAW, high=MAX_YAW)
        return Pose(triple(xyz), yaw)

    def array(self, value: Any, path: str, *, max_len: int = 64) -> list:
        if not isinstance(value, list):
            raise self.fail(path, f"expected a list, got {show_value(value)}")
        if len(value) > max_len:
            raise self.fail(path, f"expected at most {max_len} entries, got {len(value)}")
        return value


def pair(numbers: tuple[float, ...]) -> tuple[float, float]:
    """Two numbers read by `FieldReader.numbers(..., 2)`, typed as the pair they are."""
    x, y = numbers
    return x, y


def triple(numbers: tuple[float, ...]) -> tuple[float, float, float]:
    """Three numbers read by `FieldReader.numbers(..., 3)`, typed as the triple they are."""
    x, y, z = numbers
    return x, y, z


def join_path(path: str, key: str | int) -> str:
    """The JSON path of a field or list entry below `path`, as messages show it (`items[2].pose`)."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def show_value(value: Any) -> str:
    """A short JSON rendering of a bad value, so a message quotes what the file says; never fails,
    whatever the value (integers of thousands of digits, nesting thousands deep)."""
    text = _render(value, 0)
    return text if len(text) <= 60 else text[:57] + "..."


def _render(value: Any, depth: int) -> str:
    if isinstance(value, TooLongInteger):
        return repr(value)
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 1024:  # past float range
        return f"<an integer of about {int(value.bit_length() * math.log10(2)) + 1} digits>"
    if isinstance(value, (list, tuple, Mapping)):
        if depth >= 3:
            return "[...]" if not isinstance(value, Mapping) else "{...}"
        if isinstance(value, Mapping):
            entries = [f"{_render(str(k), depth + 1)}: {_render(v, depth + 1)}" for k, v in list(value.items())[:8]]
            return "{" + ", ".join(entries + (["..."] if len(value) > 8 else [])) + "}"
        entries = [_render(v, depth + 1) for v in value[:8]]
        return "[" + ", ".join(entries + (["..."] if len(value) > 8 else [])) + "]"
    try:
        return json.dumps(value)
    except (TypeError, ValueError):
        try:
            return repr(value)[:60]
        except Exception:  # a foreign object whose repr fails: still one line, no traceback
            return f"<a {type(value).__name__}>"
