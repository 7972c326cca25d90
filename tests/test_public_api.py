"""The public API: what `import vilain_tamp` offers, what it costs, and what its functions return.

Checks that help() and dir() list the API, that every package's `__all__` names attributes that
exist (and no submodule name, which a later import would overwrite), that every package imports
on its own in a fresh interpreter, that importing the package loads none of the heavy
libraries, and that `solve` and `run_episode` return their typed results on real components.
The episode record produced here must validate against the shipped episode schema.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import pkgutil
import pydoc
import subprocess
import sys
import types
from importlib import resources
from pathlib import Path

import pytest

import vilain_tamp as vt
from vilain_tamp import api
from vilain_tamp.benchmark import TASKS
from vilain_tamp.pipeline import Attempt

SRC = Path(__file__).resolve().parent.parent / "src"
PACKAGES = sorted(
    ".".join(path.relative_to(SRC).parent.parts) for path in (SRC / "vilain_tamp").rglob("__init__.py")
)
#: packages allowed to have no `__all__` yet, with the reason (their names are checked once they have one)
WITHOUT_ALL: dict[str, str] = {}  # package -> why it has no __all__ yet (none today)
API_FUNCTIONS = ["evaluate", "execute", "list_problems", "list_scenes", "load_benchmark_problem", "load_domain", "load_scene",
                 "parse_problem", "plan", "render", "run_episode", "solve"]
HEAVY = ("mujoco", "ompl", "openai", "unified_planning", "matplotlib")


def _python(code: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


# ------------------------------------------------------------------------------ what is offered
def test_help_lists_the_api() -> None:
    text = pydoc.render_doc(vt, renderer=pydoc.plaintext)
    functions = text[text.index("FUNCTIONS"):]
    for name in API_FUNCTIONS:
        assert f"\n    {name}(" in functions, f"help(vilain_tamp) does not list {name}"
        assert name in (vt.__doc__ or ""), f"the package docstring does not describe {name}"
    for name in ("SolveResult", "Evaluation", "ProblemError", "EpisodeRecord", "Scene", "Problem"):
        assert name in text


def test_dir_lists_the_api_and_every_name_resolves() -> None:
    assert set(API_FUNCTIONS) <= set(vt.__all__) <= set(dir(vt))
    for name in vt.__all__:
        value = getattr(vt, name)
        assert (getattr(value, "__doc__", None) or "").strip(), f"vilain_tamp.{name} has no docstring"
    with pytest.raises(AttributeError):
        vt.no_such_name  # noqa: B018
    assert set(api.__all__) <= set(vt.__all__)


@pytest.mark.parametrize("package", PACKAGES)
def test_all_names_existing_attributes(package: str) -> None:
    module = importlib.import_module(package)
    if not hasattr(module, "__all__"):
        assert package in WITHOUT_ALL, f"{package}/__init__.py declares no __all__"
        return
    names = list(module.__all__)
    assert len(names) == len(set(names)), f"{package}.__all__ repeats names"
    missing = [name for name in names if not hasattr(module, name)]
    assert not missing, f"{package}.__all__ names missing attributes: {missing}"
    assert set(names) <= set(dir(module))
    # A name shared with a submodule survives only if the package bound it after importing that
    # submodule (an eager import); a lazily loaded one would be overwritten by the import.
    submodules = {info.name for info in pkgutil.iter_modules(module.__path__)}
    for name in sorted(set(names) & submodules):
        importlib.import_module(f"{package}.{name}")
        assert not isinstance(getattr(module, name), types.ModuleType), (
            f"{package}.{name} is exported but importing the submodule {name} replaced it")
    namespace: dict = {}
    exec(f"from {package} import *", namespace)
    assert set(names) <= set(namespace)


def test_public_functions_and_classes_have_docstrings() -> None:
    undocumented = []
    for package in PACKAGES:
        module = importlib.import_module(package)
        for name in getattr(module, "__all__", ()):
            value = getattr(module, name)
            if (callable(value) and not isinstance(value, type(sys))) and not (value.__doc__ or "").strip():
                undocumented.append(f"{package}.{name}")
    assert not undocumented, f"public names without a docstring: {undocumented}"


# ------------------------------------------------------------------------------ what it costs
def test_every_package_imports_on_its_own() -> None:
    """In a fresh interpreter each, every public name reached first thing, so an import cycle cannot
    hide behind an earlier import (`from vilain_tamp.symbolic import validate_problem` once met
    one through the problem package's face)."""
    code = "import importlib, sys; p = importlib.import_module(sys.argv[1]); [getattr(p, n) for n in getattr(p, '__all__', ())]"
    runs = {package: subprocess.Popen([sys.executable, "-c", code, package], stdout=subprocess.PIPE,
                                      stderr=subprocess.PIPE, text=True) for package in PACKAGES}
    failed = {}
    for package, process in runs.items():
        _, err = process.communicate(timeout=120)
        if process.returncode != 0:
            failed[package] = err.strip().splitlines()[-1:]
    assert not failed, failed


def test_importing_the_package_loads_no_heavy_library() -> None:
    code = (
        "import sys, vilain_tamp\n"
        "names = dir(vilain_tamp)\n"
        "help_text = vilain_tamp.__doc__\n"
        "functions = [vilain_tamp.solve, vilain_tamp.run_episode, vilain_tamp.render, vilain_tamp.load_domain]\n"
        f"print([name for name in {HEAVY!r} if name in sys.modules])\n"
    )
    process = _python(code)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 0, err
    assert out.strip() == "[]", f"importing vilain_tamp (and reaching its functions) loaded {out.strip()}"


# ------------------------------------------------------------------------------ what it returns
def test_solve_returns_a_typed_result() -> None:
    result = vt.solve("pick_and_place", "pick_place_apple")
    assert isinstance(result, vt.SolveResult) and dataclasses.is_dataclass(result)
    assert result.success and result.feedback is None and result.message == ""
    assert [str(step) for step in result.plan] == ["(pick a_bot apple tray)", "(place a_bot apple plate)"]
    assert all(isinstance(step, vt.PlanStep) for step in result.plan)
    assert result.trajectories and all(segment.stage_path for segment in result.trajectories)
    assert isinstance(result.scene, vt.Scene) and isinstance(result.problem, vt.Problem)
    assert result.stats.total_s > 0 and result.stats.tp_attempts == 1
    data = result.to_dict(with_trajectories=True)
    assert data["success"] and len(data["trajectories"]) == len(result.trajectories)
    json.dumps(data)


def test_solve_takes_a_problem_and_a_scene_dict_and_explains_a_failure() -> None:
    from vilain_tamp.world.scene.io import to_dict

    # the problem has the apple on the plate; the scene has it on the tray
    wrong = vt.parse_problem("""
        (define (problem apple_back_to_tray) (:domain cooking)
          (:objects a_bot b_bot - robot apple - food tray plate - location)
          (:init (HandEmpty a_bot) (HandEmpty b_bot) (At apple plate) (isNotFree plate))
          (:goal (and (At apple tray))))""")
    result = vt.solve(wrong, to_dict(vt.load_scene("pick_place_apple")), seed=3)
    assert not result.success and result.trajectories == ()
    assert result.feedback is not None and result.feedback.reason == "state_mismatch"
    assert [str(step) for step in result.plan] == ["(pick a_bot apple plate)", "(place a_bot apple tray)"]
    assert "apple" in result.message and "[FAILURE]" in result.explain()
    assert result.problem is wrong and result.to_dict()["feedback"]["source"] == "motion"


def test_inputs_are_resolved_or_refused_in_one_line() -> None:
    assert vt.load_benchmark_problem("pick_and_place/01") == vt.load_benchmark_problem("pick_and_place", 1)
    assert vt.load_domain() is vt.load_domain()
    assert "pick_place_apple" in vt.list_scenes()
    problems = vt.list_problems()
    assert {p.task for p in problems} == set(TASKS) and len(problems) >= 57
    assert {p.task for p in vt.list_problems("pick_and_place")} == {"pick_and_place"}
    assert vt.plan("unsolvable").status == "unsolvable"
    for call in (lambda: vt.parse_problem("no_such_problem"), lambda: vt.load_scene("no_such_scene"),
                 lambda: vt.load_benchmark_problem("pick_and_place"), lambda: vt.run_episode(),
                 lambda: vt.run_episode("pick_and_place/01", scene="pick_place_apple", instruction="x"),
                 lambda: vt.run_episode("pick_and_place/01", max_cp=-1),
                 lambda: vt.evaluate("unused", tasks="cooking"),
                 lambda: vt.evaluate("unused", tasks="pick_and_place", limit=1, backend="slurm"),
                 lambda: vt.evaluate("unused", tasks="pick_and_place", limit=1, address="auto")):
        with pytest.raises(vt.InputError) as caught:
            call()
        assert "\n" not in str(caught.value)
    with pytest.raises(vt.ProblemError) as caught:
        vt.parse_problem("(define (problem p) (:domain cooking) (:objects apple - fruit) (:init) (:goal (and (At apple apple))))")
    assert caught.value.issues and caught.value.issues[0].line == 1
    assert "\n" not in str(caught.value) and "undeclared_type" in str(caught.value)


def _episode_validator():
    from jsonschema import Draft202012Validator
    from referencing import Registry, Resource

    folder = resources.files("vilain_tamp").joinpath("data", "schemas")
    episode, scene = (json.loads(folder.joinpath(name).read_text()) for name in ("episode.schema.json", "scene.schema.json"))
    Draft202012Validator.check_schema(episode)
    registry = Registry().with_resources([(s["$id"], Resource.from_contents(s)) for s in (episode, scene)])
    return episode, Draft202012Validator(episode, registry=registry)


def test_run_episode_returns_a_record_that_validates() -> None:
    _, validator = _episode_validator()
    solved = vt.run_episode("pick_and_place/01", max_cp=0)
    refused = vt.run_episode("pick_and_place/07", max_cp=1)  # rests_on_rim, then stopped as infeasible
    assert isinstance(solved, vt.EpisodeRecord) and solved.success and solved.goal_reached_on_ground_truth
    assert not refused.success and refused.stop.kind == "infeasible"
    assert refused.attempts[0].feedback.reason == "rests_on_rim"
    for record in (solved, refused):
        data = json.loads(json.dumps(record.to_dict()))  # as written to episode.json
        errors = [f"{error.json_path}: {error.message}" for error in validator.iter_errors(data)]
        assert not errors, errors
        assert vt.EpisodeRecord.from_dict(data) == record
    broken = dict(solved.to_dict(), colour="red")
    assert list(validator.iter_errors(broken))


def test_the_episode_schema_has_the_records_top_level_fields() -> None:
    schema, _ = _episode_validator()
    fields = [f for f in dataclasses.fields(vt.EpisodeRecord) if f.metadata.get("json", True)]  # what JSON holds
    assert set(schema["properties"]) == {f.name for f in fields}
    without_default = {f.name for f in fields
                       if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING}
    assert set(schema["required"]) == without_default
    assert schema["additionalProperties"] is False
    attempt = schema["$defs"]["attempt"]
    assert set(attempt["properties"]) == {f.name for f in dataclasses.fields(Attempt)}


def test_the_api_page_names_only_what_the_packages_export():
    """docs/api.md's table of the layers underneath: every name it lists resolves."""
    import importlib
    import re
    from pathlib import Path

    page = (Path(__file__).resolve().parent.parent / "docs" / "api.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `(vilain_tamp\.[a-z_]+)` \| (.+) \|$", page, re.MULTILINE)
    assert len(rows) >= 10
    missing = []
    for package, names in rows:
        module = importlib.import_module(package)
        for name in re.findall(r"`([A-Za-z_][A-Za-z0-9_]*)", names):
            if not hasattr(module, name):
                missing.append(f"{package}.{name}")
    assert not missing, f"docs/api.md lists names its packages do not export: {missing}"
