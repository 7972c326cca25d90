"""The contract between layers is symbolic (docs/design.md section 9): no layer decodes another's names.

What a stage is called and what a MuJoCo body is called are for people. The motion level, which
builds the stage tree, says which part of an action failed as a `Phase`; the world, which names
the bodies, says what a colliding body is as a `Part` (an arm's link, an item, a location or its
wall); a food's slices are the food in every record. These tests read every module under
src/vilain_tamp with `ast` (nothing is imported) and check, at the level of the source text, that
this holds:

- no module outside `motion` and `world` holds a stage's display name (harvested from the calls
  that build stages in `motion`: "lower object", "move to pre-place", the `grasp_` and `place_`
  heads of the MTC-style serial names, ...) or a stage type name ("SimpleGrasp", ...); the
  phases' own names (`Phase`, "retreat") are symbols, not stage names;
- no module outside `world` spells the suffixes of the bodies the world adds (`_wall`,
  `_slices`): `world/model/names.py` names them;
- no module outside `motion` and `world` finds a segment's or a failure's action by the name of
  its container (`stage_path[1]`, `<action>_<index>`; `Segment.step` says it), nor tells an arm's
  link by its name's prefix (`body.startswith(robot + "_")`; `Part.robot` says it);
- records are dicts only at the file boundary: `Feedback.from_dict` (and `Failure`'s, `Stats`'s,
  `Stop`'s) is called only by the contract itself and by FILE_READERS.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src" / "vilain_tamp"

#: The modules whose job is reading records from disk: each turns a file's JSON into the typed
#: records and nothing else calls their records' `from_dict`. An episode record
#: (`EpisodeRecord.read` / `from_dict`, with its attempts' feedback and stats and its stop) is
#: the only file of records the code reads back; everything else passes the records themselves.
FILE_READERS = {"pipeline/episode.py"}
#: The typed records of the contract that only the contract and the file readers build from dicts.
RECORDS = {"Feedback", "Failure", "Stats", "Stop", "ActionStats", "Part", "WorldSnapshot", "PerceivedPose"}

#: Modules outside motion/ and world/ that may decode a name, each with why: they build the MuJoCo
#: model whose names they read back, in the same module.
OWN_NAMES = {"execution/physics_model.py": "builds the physics model's assist welds (`assist_<robot>_...`) and "
                                           "reads them back"}
#: Calls in motion/ whose first argument is a stage's display name.
STAGE_BUILDERS = {"FunctionStage", "GeneratePoses", "ComputeIK", "JointInterpolation", "ViaHome", "RRTConnect",
                  "MoveCartesian", "ModifyScene", "SkillPoses", "ExecuteSkill", "Serial", "Fallbacks",
                  "Alternatives", "Limit", "transit", "stay"}
#: Suffixes of the bodies the world adds to a scene (world/model/names.py).
BODY_SUFFIXES = ("_wall", "_slices")


def _modules() -> dict[str, ast.Module]:
    return {path.relative_to(SRC).as_posix(): ast.parse(path.read_text(encoding="utf-8"), str(path))
            for path in sorted(SRC.rglob("*.py"))}


MODULES = _modules()


def _package(relative: str) -> str:
    return relative.split("/")[0] if "/" in relative else "<root>"


def _docstrings(tree: ast.Module) -> set[int]:
    """ids of the docstring constants of a module, its classes and functions."""
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body:
            first = node.body[0]
            if isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant):
                found.add(id(first.value))
    return found


def _texts(tree: ast.Module) -> list[tuple[int, str]]:
    """(line, text) of every string constant of a module, docstrings left out; an f-string gives
    its literal parts."""
    skip = _docstrings(tree)
    return [(node.lineno, node.value) for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in skip]


def _callee(call: ast.Call) -> str | None:
    if isinstance(call.func, ast.Name):
        return call.func.id
    return call.func.attr if isinstance(call.func, ast.Attribute) else None


def _stage_names() -> tuple[set[str], set[str]]:
    """The display names (whole names, and the literal heads of f-string names such as
    `grasp_{name}`) and the type names of the stages motion/ builds."""
    names, heads, types, phases = set(), set(), set(), set()
    for relative, tree in MODULES.items():
        if relative == "contract/failures.py":
            phases |= {node.value.value for cls in tree.body if isinstance(cls, ast.ClassDef) and cls.name == "Phase"
                       for node in cls.body if isinstance(node, ast.Assign) and isinstance(node.value, ast.Constant)}
        if _package(relative) != "motion":
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and _callee(node) in STAGE_BUILDERS and node.args:
                first = node.args[0]
                if isinstance(first, ast.Constant) and isinstance(first.value, str):
                    names.add(first.value)
                elif isinstance(first, ast.JoinedStr) and isinstance(first.values[0], ast.Constant):
                    heads.add(first.values[0].value)
            if isinstance(node, ast.keyword) and node.arg == "type_name" and isinstance(node.value, ast.Constant):
                types.add(node.value.value)
            if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "type_name" for t in node.targets) \
                    and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str):
                types.add(node.value.value)
    compound = {name for name in types if sum(c.isupper() for c in name) > 1}  # "Task" is a word, "SimpleGrasp" a type
    return (names | compound) - phases, heads


STAGE_NAMES, STAGE_HEADS = _stage_names()


def test_the_stage_names_are_harvested() -> None:
    """A guard: the test below would pass vacuously if the harvest found nothing."""
    assert {"lower object", "move to pre-place", "approach object", "lift object", "release object"} <= STAGE_NAMES
    assert {"SimpleGrasp", "SimplePlace", "ModifyPlanningScene", "MoveRelative"} <= STAGE_NAMES
    assert {"grasp_", "place_", "slice poses "} <= STAGE_HEADS


def test_no_module_outside_motion_and_world_holds_a_stage_name() -> None:
    found = []
    for relative, tree in MODULES.items():
        if _package(relative) in ("motion", "world"):
            continue
        for line, text in _texts(tree):
            if text in STAGE_NAMES or text in STAGE_HEADS:
                found.append(f"{relative}:{line}: {text!r}")
    assert not found, ("stage names outside motion/ (read failure.phase, or the record's symbols, instead):\n"
                       + "\n".join(found))


def test_no_module_outside_world_spells_a_body_suffix() -> None:
    found = [f"{relative}:{line}: {text!r}" for relative, tree in MODULES.items() if _package(relative) != "world"
             for line, text in _texts(tree) if any(suffix in text for suffix in BODY_SUFFIXES)]
    assert not found, ("body-name suffixes outside world/ (use world/model/names.py, or the symbols the "
                       "feedback carries):\n" + "\n".join(found))


def _prefix_test(node: ast.AST) -> bool:
    """`x.startswith(name + "_")` or `x.startswith(f"{name}_")`: a name's prefix decoded."""
    if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
            and node.func.attr in ("startswith", "endswith") and node.args):
        return False
    arg = node.args[0]
    if isinstance(arg, ast.BinOp) and isinstance(arg.op, ast.Add):
        return isinstance(arg.right, ast.Constant) and arg.right.value == "_"
    return (isinstance(arg, ast.JoinedStr) and isinstance(arg.values[-1], ast.Constant)
            and str(arg.values[-1].value).endswith("_") and any(isinstance(v, ast.FormattedValue) for v in arg.values))


def test_no_module_outside_motion_and_world_decodes_a_container_or_a_link_name() -> None:
    found = []
    for relative, tree in MODULES.items():
        if _package(relative) in ("motion", "world") or relative in OWN_NAMES:
            continue
        for node in ast.walk(tree):
            container = (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Attribute)
                         and node.value.attr == "stage_path" and isinstance(node.slice, ast.Constant)
                         and node.slice.value == 1)
            if container:
                found.append(f"{relative}:{node.lineno}: stage_path[1] (use Segment.step)")
            elif _prefix_test(node):
                found.append(f"{relative}:{node.lineno}: a name's prefix tested (use the record's symbols)")
    assert not found, "names decoded outside motion/ and world/:\n" + "\n".join(found)


def test_records_are_read_from_dicts_only_by_the_file_readers() -> None:
    found = []
    for relative, tree in MODULES.items():
        if _package(relative) == "contract" or relative in FILE_READERS:
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr == "from_dict" and isinstance(node.value, ast.Name) \
                    and node.value.id in RECORDS:
                found.append(f"{relative}:{node.lineno}: {node.value.id}.from_dict")
    assert not found, ("records rebuilt from dicts outside the file readers (pass the record itself; "
                       f"file readers: {sorted(FILE_READERS)}):\n" + "\n".join(found))


def test_the_file_readers_read_records() -> None:
    """Every file reader exists and does read a record, so the allowance cannot go stale."""
    for relative in FILE_READERS:
        tree = MODULES[relative]
        assert any(isinstance(node, ast.Attribute) and node.attr == "from_dict" and isinstance(node.value, ast.Name)
                   and node.value.id in RECORDS for node in ast.walk(tree)), relative
