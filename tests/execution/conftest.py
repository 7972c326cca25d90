"""Shared fixtures of the execution tests: each plan is solved once, each executor built once."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, TampResult, solve
from vilain_tamp.world.gl import RenderingUnavailable


@dataclass
class Planned:
    scene: object
    result: TampResult
    goal: tuple
    executor: object


def look(record, label: str):
    """The one observation of an execution record with this label ("start", "after step 2", ...)."""
    (found,) = [o for o in record.observations if o.label == label]
    return found


def _planned(task: str, number: int) -> Planned:
    from vilain_tamp.execution.executor import Executor

    problem = load_problem(task, number)
    scene, truth = problem.scene(), problem.ground_truth()
    cache = KitchenCache()
    result = solve(load_domain(), truth, scene, TampBudget(seed=0), cache=cache)
    assert result.success, result.feedback.render() if result.feedback else "no plan"
    try:
        executor = Executor(scene, cache=cache)
    except RenderingUnavailable as error:
        pytest.skip(f"no offscreen OpenGL library could be loaded: {error}")
    return Planned(scene, result, tuple(truth.goal), executor)


@pytest.fixture(scope="session")
def pick_place():
    """pick_and_place/01: pick the apple from the tray, place it on the plate (a_bot)."""
    return _planned("pick_and_place", 1)


@pytest.fixture(scope="session")
def obstacle():
    """pick_obstacle_dual/01: a_bot picks the apple, b_bot clears the tomato off the plate, a_bot places."""
    return _planned("pick_obstacle_dual", 1)
