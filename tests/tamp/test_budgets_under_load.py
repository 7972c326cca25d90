"""The same plan on a loaded machine (issue 25): the motion search is decided by counted work.

Reference problems are solved with CPU-bound processes running beside them (as many as the
machine has cores, at most two) and must give exactly their stored records
(tests/data/reference_plans.json: plan, feedback, stage attempts, replay checks, every waypoint).
slice_food/12 and slice_and_serve/12 are the two whose RRT-Connect searches once ran out of
their 1 s under load and came back with other motions; pick_and_place/13 fails after two
RRT-Connect searches that use up their counted checks. Nothing here measures time.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from tests.tamp.test_reference_plans import REFERENCE, _script
from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.cli import main
from vilain_tamp.contract.budgets import WALL_CLOCK_LIMIT
from vilain_tamp.symbolic.domain import load_domain

LOADED = ["slice_food/12", "slice_and_serve/12", "pick_and_place/13"]
BUSY = "while True:\n    pass\n"


@pytest.fixture(scope="module")
def busy_machine():
    """CPU-bound processes beside the test for as long as the module runs; ended by their ids."""
    count = max(1, min(2, os.cpu_count() or 1))
    loops = [subprocess.Popen([sys.executable, "-c", BUSY], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL) for _ in range(count)]
    try:
        yield loops
    finally:
        for loop in loops:
            loop.kill()
            loop.wait()


@pytest.mark.slow
@pytest.mark.parametrize("problem_id", LOADED)
def test_a_loaded_machine_gives_the_reference_plan(busy_machine, problem_id: str) -> None:
    script = _script()
    problem = next(p for p in list_problems() if p.id == problem_id)
    result = script.solve_problem(problem, load_domain())
    assert all(loop.poll() is None for loop in busy_machine)  # the load was there throughout
    assert result.stats.stop_reason != WALL_CLOCK_LIMIT
    assert script.reference_of(result) == REFERENCE[problem_id]


def test_the_counted_motion_budget_is_a_flag_and_its_end_is_said(capsys) -> None:
    code = main(["tamp", "pick_and_place", "--scene", "pick_place_apple", "--motion-queries", "20", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 1 and not data["success"]
    assert data["stats"]["stop_reason"] == "collision_queries" and data["stats"]["collision_queries"] >= 20
    assert data["feedback"]["details"]["stop_reason"] == "collision_queries"
    assert "collision query limit of 20" in data["feedback"]["message"]
