"""Fast Downward for real: solved, unsolvable, time-out, invalid input; results reused per module."""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from vilain_tamp.symbolic import (
    Atom,
    Domain,
    Literal,
    PlannerResult,
    Problem,
    example_problem_path,
    fd_exit_codes as fd,
    issues as kinds,
    load_domain,
    load_example_problem,
    plan,
    planner as planner_module,
    validate_plan,
)


@pytest.fixture(autouse=True)
def _no_cached_answers():
    """Tests that patch the planner's internals must reach them: no answer comes from the cache."""
    from vilain_tamp.symbolic import plan_cache

    plan_cache.clear()
    yield
    plan_cache.clear()


@pytest.fixture(scope="module")
def module_domain() -> Domain:
    return load_domain()


@pytest.fixture(scope="module")
def pick_result(module_domain: Domain, tmp_path_factory) -> tuple[PlannerResult, Path]:
    """Solved from a Problem object, with temporary files redirected to check they are removed."""
    scratch = tmp_path_factory.mktemp("fd-scratch")
    previous = tempfile.tempdir
    tempfile.tempdir = str(scratch)
    try:
        result = plan(module_domain, load_example_problem("pick_and_place", module_domain), time_limit_s=20)
    finally:
        tempfile.tempdir = previous
    return result, scratch


@pytest.fixture(scope="module")
def slice_result(module_domain: Domain) -> PlannerResult:
    """Solved from problem text."""
    return plan(module_domain, example_problem_path("slice_and_serve").read_text(), time_limit_s=20)


@pytest.fixture(scope="module")
def unsolvable_result(module_domain: Domain) -> PlannerResult:
    return plan(module_domain, example_problem_path("unsolvable").read_text(), time_limit_s=20)


def big_rearrangement(foods: int) -> Problem:
    """Every food moves one place along: easy for a heuristic, hopeless for blind search in 2 s."""
    locations = [f"spot{i}" for i in range(foods + 2)]
    objects = {"a_bot": "robot", "b_bot": "robot"}
    objects.update({f"food{i}": "food" for i in range(foods)})
    objects.update({location: "location" for location in locations})
    init = {Atom("HandEmpty", ("a_bot",)), Atom("HandEmpty", ("b_bot",))}
    for i in range(foods):
        init |= {Atom("At", (f"food{i}", locations[i])), Atom("isNotFree", (locations[i],))}
    goal = [Literal(Atom("At", (f"food{i}", locations[(i + 2) % len(locations)]))) for i in range(foods)]
    return Problem("big_rearrangement", "cooking", objects, init, goal)


@pytest.fixture(scope="module")
def timeout_result(module_domain: Domain) -> PlannerResult:
    return plan(module_domain, big_rearrangement(10), time_limit_s=2, search="astar(blind())")


def test_pick_and_place_is_solved(module_domain: Domain, pick_result) -> None:
    result, _ = pick_result
    assert result.status == fd.SOLVED and result.solved
    assert result.exit_code == 0 and "found a plan" in result.exit_meaning
    assert [step.action for step in result.steps] == ["pick", "place"]
    assert result.steps[0].args[1:] == ("apple", "tray") and result.steps[1].args[1:] == ("apple", "plate")
    assert result.issues == [] and result.time_s > 0 and result.limit is None
    problem = load_example_problem("pick_and_place", module_domain)
    assert validate_plan(module_domain, problem, result.steps).valid


def test_the_temporary_directory_is_removed(pick_result) -> None:
    _, scratch = pick_result
    assert list(scratch.iterdir()) == []


def test_slice_and_serve_needs_both_arms_and_respects_reachability(module_domain: Domain, slice_result) -> None:
    result = slice_result
    assert result.status == fd.SOLVED, result.log_tail
    rendered = [str(step) for step in result.steps]
    assert "(equip_tool b_bot knife knife_holder cucumber)" in rendered
    fixtures = [step for step in result.steps if step.action == "fixture"]
    assert [step.args[0] for step in fixtures] == ["a_bot"]
    assert all(step.args[0] == "b_bot" for step in result.steps if "knife" in step.args)
    assert rendered[-1].startswith("(serve_food") and len(rendered) == 7  # optimal
    problem = load_example_problem("slice_and_serve", module_domain)
    assert validate_plan(module_domain, problem, result.steps).valid


def test_result_dict(slice_result) -> None:
    data = slice_result.to_dict()
    assert {"status", "plan", "time_s", "exit_code", "exit_meaning", "issues"} <= set(data)
    assert data["status"] == "solved" and data["plan"][3] == "(equip_tool b_bot knife knife_holder cucumber)"
    assert data["exit_code"] == 0 and data["issues"] == []


def test_unsolvable_is_reported_as_such(unsolvable_result) -> None:
    result = unsolvable_result
    assert result.status == fd.UNSOLVABLE and result.steps == []
    assert result.exit_code in (10, 11)
    assert "no plan exists" in result.exit_meaning or "unsolvable" in result.exit_meaning
    assert result.exit_meaning.startswith(f"Fast Downward exit code {result.exit_code} (")


def test_a_hard_problem_times_out(timeout_result) -> None:
    result = timeout_result
    assert result.status == fd.TIMEOUT, (result.exit_code, result.log_tail)
    assert result.steps == [] and "time" in result.exit_meaning
    assert result.limit == fd.CPU_TIME_LIMIT and result.to_dict()["limit"] == "cpu_time_limit"  # FD's own limit


def test_an_invalid_problem_does_not_start_the_planner(module_domain: Domain, monkeypatch) -> None:
    def no_planner(*args, **kwargs):
        raise AssertionError("Fast Downward must not be started for an invalid problem")

    monkeypatch.setattr(subprocess, "Popen", no_planner)
    text = example_problem_path("slice_and_serve").read_text().replace("(HandEmpty a_bot)", "(HandEmtpy a_bot)")
    result = plan(module_domain, text)
    assert result.status == fd.INVALID_INPUT and result.exit_code is None
    assert [issue.kind for issue in result.issues] == [kinds.UNKNOWN_PREDICATE]
    assert result.issues[0].suggestion == "HandEmpty" and result.issues[0].line == 12
    assert "not started" in result.exit_meaning
    bad_object = load_example_problem("pick_and_place", module_domain).with_init_added([Atom("At", ("pear", "tray"))])
    result = plan(module_domain, bad_object)
    assert result.status == fd.INVALID_INPUT and result.issues[0].kind == kinds.UNKNOWN_OBJECT
    assert result.issues[0].line is None  # positions would refer to text the caller never saw
    assert plan(module_domain, b"\x00junk").issues[0].kind == kinds.NOT_TEXT


def test_a_missing_planner_is_an_error_record(module_domain: Domain, monkeypatch) -> None:
    monkeypatch.setattr(planner_module, "find_fast_downward", lambda: None)
    result = plan(module_domain, load_example_problem("pick_and_place", module_domain))
    assert result.status == fd.ERROR and result.issues[0].kind == kinds.PLANNER_NOT_FOUND


def test_the_outer_timeout_kills_a_wedged_planner(module_domain: Domain, monkeypatch) -> None:
    monkeypatch.setattr(planner_module, "_outer_timeout", lambda limit: 0.01)
    result = plan(module_domain, load_example_problem("pick_and_place", module_domain))
    assert result.status == fd.TIMEOUT and result.exit_code is None
    assert "stopped Fast Downward" in result.exit_meaning
    assert result.limit == fd.WALL_CLOCK_LIMIT  # the safety net, said as such


def test_internal_errors_are_not_input_errors(module_domain: Domain, monkeypatch) -> None:
    def broken(*args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(planner_module, "_run", broken)
    result = plan(module_domain, load_example_problem("pick_and_place", module_domain))
    assert result.status == fd.ERROR and result.issues[0].kind == kinds.INTERNAL_ERROR
    assert "disk on fire" in result.issues[0].message


def test_bad_arguments_are_programming_errors(module_domain: Domain) -> None:
    problem = load_example_problem("pick_and_place", module_domain)
    for kwargs in ({"time_limit_s": 0}, {"time_limit_s": float("nan")}, {"memory_limit_mb": 1}, {"search": ""}):
        with pytest.raises(ValueError):
            plan(module_domain, problem, **kwargs)


def test_the_command_line_has_both_limits_and_no_shell() -> None:
    driver = planner_module.find_fast_downward()
    assert driver is not None and driver.name == "fast-downward.py" and driver.parent.name == "downward"
    command = planner_module.fast_downward_command(driver, "d.pddl", "p.pddl", "sas_plan", 2.5, 1024, "astar(lmcut())")
    assert command[:2] == [sys.executable, str(driver)]
    assert command[command.index("--overall-time-limit") + 1] == "3s"
    assert command[command.index("--overall-memory-limit") + 1] == "1024M"
    assert command[-2:] == ["--search", "astar(lmcut())"]


@pytest.mark.parametrize(
    "code, status",
    [
        (0, fd.SOLVED), (10, fd.UNSOLVABLE), (11, fd.UNSOLVABLE), (12, fd.UNSOLVED), (21, fd.TIMEOUT),
        (22, fd.OUT_OF_MEMORY), (23, fd.TIMEOUT), (24, fd.TIMEOUT), (31, fd.INVALID_INPUT), (34, fd.ERROR),
        (35, fd.ERROR), (232, fd.TIMEOUT), (-9, fd.TIMEOUT), (-11, fd.ERROR), (99, fd.ERROR),
    ],
)
def test_exit_codes_have_statuses_and_words(code: int, status: str) -> None:
    entry = fd.describe(code)
    assert entry.status == status
    meaning = fd.exit_meaning(code)
    assert meaning.startswith(f"Fast Downward exit code {code} (") and len(meaning) > 40


def test_auto_search_is_optimal_for_small_problems_and_greedy_for_large(module_domain: Domain, slice_result) -> None:
    """`search="auto"` (the default) names the configuration it ran: A* with LM-cut on the
    benchmark's problems (at most 4 goal literals), greedy FF beyond OPTIMAL_UP_TO_GOALS."""
    assert planner_module.DEFAULT_SEARCH == planner_module.AUTO_SEARCH
    assert slice_result.solved and slice_result.search == planner_module.OPTIMAL_SEARCH
    small, large = big_rearrangement(planner_module.OPTIMAL_UP_TO_GOALS), big_rearrangement(12)
    assert planner_module.resolve_search("auto", small) == planner_module.OPTIMAL_SEARCH
    assert planner_module.resolve_search("auto", large) == planner_module.SATISFICING_SEARCH
    assert planner_module.resolve_search("astar(blind())", large) == "astar(blind())"  # an explicit choice stands
    result = plan(module_domain, large, time_limit_s=20)
    assert result.solved and result.search == planner_module.SATISFICING_SEARCH
    assert validate_plan(module_domain, large, result.steps).valid
