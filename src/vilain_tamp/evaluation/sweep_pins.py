"""Settings a whole sweep shares, pinned in a file of its directory: a resume must ask the same.

Why: the poses an episode plans on and the protocol corrective planning runs under change every
number, but they are not part of an episode's key; a sweep whose episodes mixed two would pool
two experiments into one row. So each is written beside results.jsonl (poses.json, protocol.json)
and a resume that asks for another is refused, naming the flags.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from vilain_tamp.errors import InputError

__all__ = ["PROTOCOL_FILE", "pin_protocol", "pin_setting", "pin_sweep"]

PROTOCOL_FILE = "protocol.json"


def pin_setting(path: Path, asked: dict[str, Any], default: dict[str, Any], flags: str, resume: bool) -> None:
    """Write what this sweep asks to `path`; a resume must ask what is there (or, for a sweep from
    before the file existed, the `default`), else `InputError` naming `flags`."""
    results = path.parent / "results.jsonl"
    before: Any = None
    if resume and path.is_file():
        try:
            before = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            before = None
    elif resume and results.is_file():
        before = default
    if before is not None and before != asked:
        said = ", ".join(f"{k}={v}" for k, v in before.items()) if isinstance(before, dict) else str(before)
        raise InputError(f"{path.parent} holds a sweep run with {said}: resume with the same {flags}, or choose "
                         "another --out")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(asked) + "\n", encoding="utf-8")


def pin_protocol(out: Path, protocol: str, from_recorded_failures: bool, resume: bool, icl_source: str = "same") -> None:
    """DIR/protocol.json: the sweep's protocol, whether it starts from recorded failures and where
    its in-context examples come from."""
    pin_setting(out / PROTOCOL_FILE, {"protocol": protocol, "from_recorded_failures": from_recorded_failures,
                                      "icl_source": icl_source},
                {"protocol": "robust", "from_recorded_failures": False, "icl_source": "same"},
                "--protocol, --from-recorded-failures and --icl-source", resume)


def pin_sweep(out: Path, *, resume: bool, poses: str = "truth", box_noise: float = 0.0, observation: str | None = None,
              prompt_style: str = "project", box_format: str | None = None, protocol: str = "robust",
              from_recorded_failures: bool = False, icl_source: str = "same") -> None:
    """Everything a sweep pins, as the CLI and the API both ask it: the poses (DIR/poses.json), how
    the model is asked (DIR/asking.json) and the protocol (DIR/protocol.json)."""
    pin_setting(out / "poses.json", {"poses": poses, "box_noise": float(box_noise or 0.0)},
                {"poses": "truth", "box_noise": 0.0}, "--poses/--box-noise", resume)
    pin_setting(out / "asking.json", {"observation": observation, "prompt_style": prompt_style, "box_format": box_format},
                {"observation": None, "prompt_style": "project", "box_format": None},
                "--observation/--prompt-style/--box-format", resume)
    pin_protocol(out, protocol, from_recorded_failures, resume, icl_source)
