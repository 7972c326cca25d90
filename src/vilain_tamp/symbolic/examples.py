"""The built-in example problems of the cooking domain, by name.

Tests, benchmarks, the CLI and demos all need the same few problems (pick and place, slice and
serve, an unsolvable one); naming them here keeps everyone on the same files.
"""

from __future__ import annotations

from pathlib import Path

from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.validate import validate_problem


def examples_dir() -> Path:
    return Path(__file__).resolve().parent.parent / "data" / "cooking" / "problems"


def list_example_problems() -> list[str]:
    """Names of the built-in problems (file names without `.pddl`), sorted."""
    return sorted(path.stem for path in examples_dir().glob("*.pddl"))


def example_problem_path(name: str) -> Path:
    """The file of a built-in problem; `name` may carry the `.pddl` suffix. Raises InputError."""
    stem = name[:-5] if name.lower().endswith(".pddl") else name
    available = list_example_problems()
    match = next((candidate for candidate in available if candidate.lower() == stem.lower()), None)
    if match is None:
        raise InputError(f"no built-in example problem named '{name}'; available: {', '.join(available)}")
    return examples_dir() / f"{match}.pddl"


def load_example_problem(name: str, domain: Domain | None = None) -> Problem:
    """A built-in problem, parsed (they are valid; a broken one is reported as InputError)."""
    path = example_problem_path(name)
    report = validate_problem(path.read_text(encoding="utf-8"), domain or load_domain(), cross_check=False)
    if report.problem is None:
        raise InputError(f"built-in problem is invalid: {report.render()}", where=str(path))
    return report.problem
