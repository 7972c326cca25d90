"""Validation, including the unified-planning cross-check, does work linear in the problem size.

No time is measured. For our reader the test counts the Python function calls it makes; for the
cross-check it counts how often unified-planning reads an object's name, which is what a lookup
that scans the objects does once per object it passes. Each is counted for a problem with N
objects and N facts and for one twice its size: linear work doubles, a scan per lookup quadruples.
"""

from __future__ import annotations

import sys

import pytest

from tests.symbolic.conftest import size_problem as _problem
from vilain_tamp.symbolic import Domain, validate_problem
from vilain_tamp.symbolic.up_check import cross_check


def _calls(work) -> int:
    count = 0

    def profile(frame, event, arg):
        nonlocal count
        if event == "call":
            count += 1

    sys.setprofile(profile)
    try:
        work()
    finally:
        sys.setprofile(None)
    return count


def test_our_reader_makes_calls_linear_in_the_problem_size(domain: Domain) -> None:
    small, large = _problem(300), _problem(600)
    calls_small = _calls(lambda: validate_problem(small, domain, cross_check=False))
    calls_large = _calls(lambda: validate_problem(large, domain, cross_check=False))
    assert calls_large < 2.3 * calls_small, (calls_small, calls_large)


def test_the_cross_check_looks_objects_up_in_linear_time(domain: Domain, monkeypatch: pytest.MonkeyPatch) -> None:
    from unified_planning.model.object import Object

    reads = 0
    name = Object.name

    def counted(self: Object) -> str:
        nonlocal reads
        reads += 1
        return name.fget(self)

    monkeypatch.setattr(Object, "name", property(counted))
    counts = {}
    for foods in (300, 600):
        text = _problem(foods)
        reads = 0
        assert cross_check(text, domain) == []
        counts[foods] = reads
    # 311 and 611 objects, as many facts: a few reads per object and fact, not one per pair.
    assert counts[600] < 2.3 * counts[300] and counts[600] < 20 * 611, counts


def test_the_cross_check_still_rejects_what_unified_planning_rejects(domain: Domain) -> None:
    text = _problem(50)
    assert cross_check(text, domain) == []
    clash = text.replace("knife - tool", "knife f7 - tool")  # f7 declared twice: unified-planning refuses
    (issue,) = cross_check(clash, domain)
    assert issue.kind == "rejected_by_unified_planning" and "f7" in issue.message
    unknown = text.replace("(At f3 tray)", "(At nowhere tray)")  # an undeclared object
    (issue,) = cross_check(unknown, domain)
    assert issue.kind == "rejected_by_unified_planning" and "nowhere" in issue.message
