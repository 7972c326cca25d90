"""Scene files on disk: a `Scene` to JSON and back, written so that diffs stay readable.

`save` checks a scene again before writing it, so no file is ever written that `load` could
not read; `load` turns every problem with a file (missing, too large, not JSON, not a scene)
into a `SceneError` naming the file and the field.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from vilain_tamp.world.scene.fields import json_int
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import FORMAT_VERSION, Pose, Scene, SceneError

_MAX_FILE_BYTES = 1 << 20


def _r(v: float) -> float:
    return round(float(v), 6)


def _pose_dict(pose: Pose) -> dict:
    out: dict[str, Any] = {"xyz": [_r(v) for v in pose.xyz]}
    if pose.yaw:
        out["yaw"] = _r(pose.yaw)
    return out


def to_dict(scene: Scene) -> dict:
    """The JSON-ready dict of a scene (what `save` writes and `parse` reads back)."""
    out: dict[str, Any] = {"format": FORMAT_VERSION, "name": scene.name}
    if scene.description:
        out["description"] = scene.description
    robots = []
    for robot in scene.robots:
        rd: dict[str, Any] = {"name": robot.name, "model": robot.model, "base": _pose_dict(robot.base)}
        if robot.home is not None:
            rd["home"] = [_r(v) for v in robot.home]
        robots.append(rd)
    out["robots"] = robots
    out["fixtures"] = [
        {"name": f.name, "kind": f.kind, "size": [_r(v) for v in f.size], "pose": _pose_dict(f.pose), "rgba": [_r(v) for v in f.rgba]}
        for f in scene.fixtures
    ]
    locations = []
    for loc in scene.locations:
        ld: dict[str, Any] = {
            "name": loc.name,
            "kind": loc.kind,
            "centre": [_r(v) for v in loc.centre],
            "size": [_r(v) for v in loc.size],
            "rgba": [_r(v) for v in loc.rgba],
        }
        if loc.on != "table":
            ld["on"] = loc.on
        locations.append(ld)
    out["locations"] = locations
    items = []
    for item in scene.items:
        idict: dict[str, Any] = {
            "name": item.name,
            "kind": item.kind,
            "shape": item.shape,
            "size": [_r(v) for v in item.size],
            "rgba": [_r(v) for v in item.rgba],
            "pose": _pose_dict(item.pose),
            "on": item.on,
        }
        if item.parts:
            idict["parts"] = [
                {"shape": pt.shape, "size": [_r(v) for v in pt.size], "offset": [_r(v) for v in pt.offset], "rgba": [_r(v) for v in pt.rgba]}
                for pt in item.parts
            ]
        items.append(idict)
    out["items"] = items
    return out


def dumps(scene: Scene) -> str:
    """Scene as pretty JSON text: one object per line inside each list, for readable diffs."""
    data = to_dict(scene)
    lines = ["{"]
    keys = list(data)
    for n, key in enumerate(keys):
        comma = "," if n < len(keys) - 1 else ""
        value = data[key]
        if isinstance(value, list):
            lines.append(f'  "{key}": [')
            for k, entry in enumerate(value):
                lines.append("    " + json.dumps(entry) + ("," if k < len(value) - 1 else ""))
            lines.append("  ]" + comma)
        else:
            lines.append(f'  "{key}": {json.dumps(value)}{comma}')
    lines.append("}")
    return "\n".join(lines) + "\n"


def save(scene: Scene, path: str | Path) -> None:
    """Write a scene file (validated again first, so we never write one we could not read)."""
    parse(to_dict(scene), str(path))
    Path(path).write_text(dumps(scene), encoding="utf-8")


def load(path: str | Path) -> Scene:
    """Read and validate a scene file; every problem is a SceneError naming file and field."""
    source = str(path)
    try:
        if Path(path).stat().st_size > _MAX_FILE_BYTES:
            raise SceneError(f"file larger than {_MAX_FILE_BYTES // 1024} KiB; a scene file is a few KiB", path="(file)", source=source)
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError("no such file", path="(file)", source=source) from None
    except (OSError, UnicodeDecodeError) as error:
        raise SceneError(f"cannot read the file: {error}", path="(file)", source=source) from None
    try:
        # integers too long to be numbers stay markers, so the reader names their path (json_int)
        data = json.loads(text, parse_int=json_int)
    except json.JSONDecodeError as error:
        raise SceneError(f"not valid JSON: {error.msg}", path=f"line {error.lineno} column {error.colno}", source=source) from None
    except RecursionError:
        raise SceneError("JSON nested too deeply", path="(file)", source=source) from None
    except ValueError as error:  # anything else json.loads refuses (a number it cannot convert)
        raise SceneError(f"not valid JSON or a number too large: {error}", path="(file)", source=source) from None
    return parse(data, source)
