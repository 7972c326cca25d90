"""The example scenes shipped in vilain_tamp/data/scenes, and finding a scene by path or name.

Commands take `--scene` as a file path or as the name of a shipped example; this is the one
place that decides which is meant and lists the known names when neither fits.
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # reading a scene needs numpy; naming the examples (a command's --help) does not
    from vilain_tamp.world.scene.types import Scene


def _examples_folder():
    return resources.files("vilain_tamp").joinpath("data", "scenes")


def list_example_scenes() -> list[str]:
    """Names of the example scenes shipped in vilain_tamp/data/scenes (without .json)."""
    return sorted(p.name[:-5] for p in _examples_folder().iterdir() if p.name.endswith(".json"))


def example_scene_path(name: str) -> Path:
    """Path of a shipped example scene; InputError listing the known names if there is none."""
    stem = name[:-5] if name.endswith(".json") else name
    if re.match(r"^[A-Za-z0-9_-]+$", stem):
        candidate = _examples_folder().joinpath(f"{stem}.json")
        if candidate.is_file():
            return Path(str(candidate))
    raise InputError(f"no example scene {name!r} (known: {', '.join(list_example_scenes())})")


def resolve_scene(path_or_name: str | Path) -> "Scene":
    """Load a scene given a file path or the name of a shipped example scene."""
    from vilain_tamp.world.scene.io import load

    path = Path(path_or_name)
    if path.exists() or len(path.parts) > 1:
        return load(path)
    text = str(path_or_name)
    stem = text[:-5] if text.endswith(".json") else text
    if stem in list_example_scenes():
        return load(example_scene_path(stem))
    raise InputError(
        f"{text}: no such scene file or example scene (examples: {', '.join(list_example_scenes())})"
    )
