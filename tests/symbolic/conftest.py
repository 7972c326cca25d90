"""Shared fixtures: the built-in domain and the example problems, read once per session."""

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
