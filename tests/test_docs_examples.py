"""The documentation's examples run as written, and its scene examples are scenes.

Every fenced ```python block of docs/*.md is executed on its own, in a fresh namespace, from an
empty working directory: each block must be self-contained. Every ```json block of
docs/scene-format.md must be a scene the reader accepts and the JSON Schema validates, and the
format reference must name every field the schema has.
"""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parent.parent / "docs"
_FENCE = re.compile(r"^```([A-Za-z0-9_+-]*)[ \t]*\n(.*?)^```[ \t]*$", re.DOTALL | re.MULTILINE)


def _blocks(language: str, names: tuple[str, ...] | None = None) -> list[tuple[str, str]]:
    """(file:line, code) of every fenced block in that language, in file order."""
    found = []
    for path in sorted(DOCS.glob("*.md")):
        if names is not None and path.name not in names:
            continue
        text = path.read_text(encoding="utf-8")
        for match in _FENCE.finditer(text):
            if match.group(1) == language:
                line = text.count("\n", 0, match.start()) + 1
                found.append((f"{path.name}:{line}", match.group(2)))
    return found


PYTHON = _blocks("python")
SCENES = _blocks("json", ("scene-format.md",))


def test_the_documents_have_examples() -> None:
    """A guard: the tests below would pass vacuously if the fence pattern stopped matching."""
    files = {where.partition(":")[0] for where, _ in PYTHON}
    assert {"api.md", "scene-format.md", "episode-record.md", "adding-a-skill.md"} <= files
    assert len(PYTHON) >= 10 and SCENES


@pytest.mark.parametrize("where, code", PYTHON, ids=[where for where, _ in PYTHON])
def test_python_example_runs(where: str, code: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from vilain_tamp.motion.skills import SKILLS

    monkeypatch.chdir(tmp_path)
    with SKILLS.registered():  # a skill an example declares (adding-a-skill.md) is gone afterwards
        exec(compile(code, where, "exec"), {"__name__": "__docs_example__"})


@pytest.mark.parametrize("where, text", SCENES, ids=[where for where, _ in SCENES])
def test_scene_example_is_a_valid_scene(where: str, text: str) -> None:
    from jsonschema import Draft202012Validator

    from vilain_tamp.world.scene.reader import parse

    data = json.loads(text)
    parse(data, where)
    schema = json.loads(resources.files("vilain_tamp").joinpath("data", "schemas", "scene.schema.json").read_text())
    errors = [f"{error.json_path}: {error.message}" for error in Draft202012Validator(schema).iter_errors(data)]
    assert not errors, errors


def test_the_scene_reference_names_every_field() -> None:
    schema = json.loads(resources.files("vilain_tamp").joinpath("data", "schemas", "scene.schema.json").read_text())
    reference = (DOCS / "scene-format.md").read_text(encoding="utf-8")
    objects = [schema] + [d for d in schema["$defs"].values() if d.get("type") == "object"]
    fields = {key for definition in objects for key in definition["properties"]}
    missing = sorted(key for key in fields if f"`{key}`" not in reference)
    assert not missing, f"docs/scene-format.md does not describe: {missing}"
