"""The fast path (translator in-process + search binary) answers exactly as the driver does.

Why: the fast path exists only to save start-up time; any difference in plans, statuses or exit
codes from the driver script would be a change of planner. Compared on every benchmark problem's
ground truth, plus the unsolvable example, a time-out, the fallbacks and the result cache.
"""

from __future__ import annotations

import filecmp
from pathlib import Path

import pytest

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.symbolic import (
    Domain,
    PlannerResult,
    example_problem_path,
    fd_exit_codes as fd,
    fd_fast,
    load_domain,
    plan,
    plan_cache,
    planner as planner_module,
)

DRIVER_MARK = "Planner time:"  # the driver's last log line; the fast path never prints it


@pytest.fixture(scope="module")
def domain() -> Domain:
    return load_domain()


@pytest.fixture(autouse=True)
def fresh_cache() -> None:
    plan_cache.clear()


@pytest.fixture
def translations(monkeypatch) -> list[bool]:
    """One entry per in-process translation: True when it produced a SAS file."""
    seen: list[bool] = []
    original = fd_fast.translate

    def spy(*args):
        done = original(*args)
        seen.append(done is not None)
        return done

    monkeypatch.setattr(fd_fast, "translate", spy)
    return seen


def outcome(result: PlannerResult) -> tuple:
    return result.status, result.exit_code, [str(step) for step in result.steps], [i.kind for i in result.issues]


def test_plans_are_identical_to_the_driver_on_every_benchmark_problem(domain: Domain, translations) -> None:
    problems = list_problems()
    assert len(problems) >= 50
    for problem in problems:
        truth = problem.ground_truth(domain)
        fast = plan(domain, truth, cache=False)
        assert translations.pop() is True and DRIVER_MARK not in fast.log_tail, problem.id
        driver = plan(domain, truth, fast=False, cache=False)
        assert translations == [] and DRIVER_MARK in driver.log_tail
        assert outcome(fast) == outcome(driver), problem.id
        assert fast.exit_meaning == driver.exit_meaning


def test_unsolvable_reads_the_same(domain: Domain) -> None:
    text = example_problem_path("unsolvable").read_text()
    fast, driver = plan(domain, text, cache=False), plan(domain, text, fast=False, cache=False)
    assert fast.status == fd.UNSOLVABLE and outcome(fast) == outcome(driver)


def test_the_translator_is_the_builds_own_copy() -> None:
    import fast_downward.translate as translate

    driver = planner_module.find_fast_downward()
    assert driver is not None
    build_copy = driver.parent / "builds" / "release" / "bin" / "fast_downward" / "translate"
    installed = Path(translate.__file__).parent
    for source in build_copy.rglob("*.py"):
        twin = installed / source.relative_to(build_copy)
        assert twin.is_file() and filecmp.cmp(source, twin, shallow=False), source.name


def test_a_time_limit_still_holds_on_the_fast_path(domain: Domain, translations) -> None:
    from tests.symbolic.test_symbolic_planner import big_rearrangement

    result = plan(domain, big_rearrangement(10), time_limit_s=2, search="astar(blind())")
    assert translations == [True] and DRIVER_MARK not in result.log_tail
    assert result.status == fd.TIMEOUT and result.exit_code is not None and result.time_s < 10


def test_a_failing_translator_falls_back_to_the_driver(domain: Domain, monkeypatch) -> None:
    monkeypatch.setattr(fd_fast, "translate", lambda *args: None)
    result = plan(domain, example_problem_path("pick_and_place").read_text())
    assert result.status == fd.SOLVED and DRIVER_MARK in result.log_tail


def test_large_problems_and_the_environment_switch_use_the_driver(domain: Domain, monkeypatch) -> None:
    text = example_problem_path("pick_and_place").read_text()
    monkeypatch.setattr(fd_fast, "MAX_GROUNDINGS", 0)
    assert DRIVER_MARK in plan(domain, text, cache=False).log_tail
    monkeypatch.undo()
    monkeypatch.setenv(fd_fast.DISABLE_VARIABLE, "1")
    assert DRIVER_MARK in plan(domain, text, cache=False).log_tail
    monkeypatch.delenv(fd_fast.DISABLE_VARIABLE)
    assert DRIVER_MARK not in plan(domain, text, cache=False).log_tail


def test_signals_read_as_the_driver_reports_them() -> None:
    assert fd_fast.driver_exit_code(-24) == 232 and fd.describe(232).status == fd.TIMEOUT
    assert fd_fast.driver_exit_code(11) == 11
    assert fd_fast.search_time_limit(30, 0.2) == 29 and fd_fast.search_time_limit(1, 1.5) == 0


def test_repeated_questions_are_answered_from_the_cache(domain: Domain, monkeypatch) -> None:
    text = example_problem_path("slice_and_serve").read_text()
    first = plan(domain, text)
    calls: list[object] = []
    monkeypatch.setattr(planner_module, "_run", lambda *args, **kwargs: calls.append(args) or (0, ""))
    second = plan(domain, text)
    assert calls == [] and outcome(second) == outcome(first) and plan_cache.stats()["hits"] == 1
    second.steps.clear()
    assert plan(domain, text).steps == first.steps  # each hit is its own copy
    plan(domain, text, time_limit_s=7)  # other limits: a new question, so the planner is asked
    assert calls


def test_time_outs_are_not_cached(domain: Domain) -> None:
    from tests.symbolic.test_symbolic_planner import big_rearrangement

    plan(domain, big_rearrangement(10), time_limit_s=1, search="astar(blind())")
    assert plan_cache.stats()["entries"] == 0
