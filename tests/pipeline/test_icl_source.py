"""Where in-context examples come from (`--icl-source`): the same task, the other tasks in turn, or a named task."""

from __future__ import annotations

import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.icl import icl_pairs
from vilain_tamp.pipeline.methods import MethodSettings
from vilain_tamp.symbolic.domain import load_domain

DOMAIN = load_domain()


def _sources(source: str, n: int, task: str = "pick_and_place", number: int = 1) -> list[str]:
    chosen = icl_pairs(task, number, n, DOMAIN, source)
    return [instruction for instruction, _, _ in chosen]


def test_same_other_and_a_named_task_never_show_the_problem_itself() -> None:
    assert _sources("same", 1) == [load_problem("pick_and_place", 2).instruction]
    other = _sources("other", 2)  # the first problem of each other task, in benchmark order
    assert other == [load_problem("pick_obstacle_dual", 1).instruction, load_problem("pick_obstacle_single", 1).instruction]
    assert _sources("slice_food", 1) == [load_problem("slice_food", 1).instruction]
    assert _sources("pick_and_place", 1, number=1) == [load_problem("pick_and_place", 2).instruction]
    _, text, steps = icl_pairs("pick_and_place", 1, 1, DOMAIN, "other")[0]
    assert "(:goal" in text and steps  # the example's problem and a plan that solves it


def test_an_unknown_source_is_refused_before_anything_runs() -> None:
    with pytest.raises(InputError, match="unknown in-context example source 'kitchen'"):
        MethodSettings(interpreter="vilain", icl=1, icl_source="kitchen").check()
    with pytest.raises(InputError, match="unknown protocol 'strict'"):
        MethodSettings(protocol="strict").check()
