"""Shared fixtures: the built-in domain and the example problems, read once per session; big problems."""

from __future__ import annotations

import pytest

from vilain_tamp.symbolic import Domain, Problem, example_problem_path, load_domain, load_example_problem


@pytest.fixture(scope="session")
def domain() -> Domain:
    return load_domain()


@pytest.fixture(scope="session")
def slice_text() -> str:
    return example_problem_path("slice_and_serve").read_text(encoding="utf-8")


@pytest.fixture(scope="session")
def slice_problem(domain: Domain) -> Problem:
    return load_example_problem("slice_and_serve", domain)


@pytest.fixture(scope="session")
def pick_problem(domain: Domain) -> Problem:
    return load_example_problem("pick_and_place", domain)


def size_problem(foods: int, extra_facts: str = "", goal: str = "") -> str:
    """A valid problem with `foods` extra foods, one `(At f<i> tray)` fact a line for each."""
    names = " ".join(f"f{i}" for i in range(foods))
    facts = "".join(f"  (At f{i} tray)\n" for i in range(foods))
    return (
        "(define (problem size)\n (:domain cooking)\n (:objects\n  a_bot b_bot - robot\n"
        "  tray cutting_board knife_holder plate plate2 bowl - location\n"
        f"  carrot {names} - food\n  knife - tool)\n"
        " (:init (At carrot tray) (At knife knife_holder) (HandEmpty a_bot) (HandEmpty b_bot)\n"
        "  (isNotFree knife_holder) (isNotFree tray) (isWorkspace cutting_board) (ToolHolder knife_holder)\n"
        f"{facts}{extra_facts} )\n"
        f" (:goal (and (isSliced carrot) {goal})))\n"
    )
