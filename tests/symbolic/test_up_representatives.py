"""The cross-check's thinned text: same verdict and positions as the full text, far fewer facts.

unified-planning rejects a few things our reader accepts (a vertical tab or form feed is a
separator for us, part of a name for it); those are the cases where the thinned text must give
the very same issue as the full one, wherever the offending fact is and however often it repeats.
"""

from __future__ import annotations

import re

import pytest

from tests.symbolic.conftest import size_problem
from vilain_tamp.symbolic import Domain, validate_problem
from vilain_tamp.symbolic.problem.reader import read_problem_sections
from vilain_tamp.symbolic.up_check import cross_check
from vilain_tamp.symbolic.up_representatives import representative_text


def _thinned(text: str, domain: Domain) -> str:
    reading = read_problem_sections(text, domain)
    assert reading.problem is not None, reading.issues
    return representative_text(text, reading.sections, reading.problem, domain)


def test_repeated_facts_and_unused_objects_are_blanked_in_place(domain: Domain) -> None:
    text = size_problem(500, goal="(At f5 plate)")
    thinned = _thinned(text, domain)
    assert len(thinned) == len(text)
    assert [m.start() for m in re.finditer("\n", thinned)] == [m.start() for m in re.finditer("\n", text)]
    assert re.findall(r"\(At f\d+ tray\)", thinned) == []  # (At carrot tray), a food too, stands for all 500
    assert "(At carrot tray)" in thinned
    declared = re.search(r"carrot(.*?)- food", thinned, re.S)
    assert declared is not None
    assert declared.group(1).split() == ["f5", "f499"]  # used in the goal; the last of its group
    assert "(At f5 plate)" in thinned and "(HandEmpty a_bot)" in thinned and "(HandEmpty b_bot)" not in thinned
    assert cross_check(thinned, domain) == []


@pytest.mark.parametrize(
    "old, new",
    [
        ("(At f30 tray)", "(At\vf30 tray)"),  # a vertical tab: part of the predicate's name for unified-planning
        ("(At f30 tray)", "(At f30\ftray)"),  # a form feed inside a fact
        ("(At f30 tray)", "(At f30 tray)\f"),  # a form feed between facts
        ("(At f300 tray)", "(At f300\ftray)"),  # late, after hundreds of facts of another shape
    ],
)
def test_the_thinned_text_gets_the_same_issue_as_the_full_text(domain: Domain, old: str, new: str) -> None:
    text = size_problem(400, goal="(At f5 plate)", extra_facts=f"  {old}\n  {old}\n").replace(old, new)  # and it repeats at the end
    assert validate_problem(text, domain, cross_check=False).valid  # our reader accepts it
    full = cross_check(text, domain)
    assert full and full[0].kind == "rejected_by_unified_planning"
    assert validate_problem(text, domain).issues == full
    assert cross_check(_thinned(text, domain), domain, source=text) == full


def test_small_problems_keep_their_first_two_facts(domain: Domain) -> None:
    text = size_problem(0, "  (At carrot tray)\n")  # a repeat of the first fact
    thinned = _thinned(text, domain)
    assert thinned.count("(At carrot tray)") == 1 and thinned.count("(At knife knife_holder)") == 1
