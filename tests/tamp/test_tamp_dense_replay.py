"""An independent dense replay of every successful benchmark solution (rules interpreter, CP 3).

Each episode's final problem is solved again (same seed: the same solution) and its segments are
replayed from the start state at 1 mm of travel and 0.1 degree per joint between two checks: no
contact may appear other than the ones each stage recorded as allowed, and those must be of an
admissible kind (motion/validation.py). Every configuration is queried with the plain checker
(`exhaustive`), so this check shares nothing with the clearance walk the planner and the default
replay use (world/clearance.py).
"""

import math

import pytest

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.validation import replay_solution
from vilain_tamp.pipeline.episode import EpisodeSpec
from vilain_tamp.pipeline.run import run_episode
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.knowledge import load_knowledge
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, solve
from vilain_tamp.world.state import initial_state

DOMAIN = load_domain()
KNOWLEDGE = load_knowledge()
PROBLEMS = [p for p in list_problems() if not p.infeasible]


@pytest.mark.slow
@pytest.mark.parametrize("problem", PROBLEMS, ids=lambda p: p.id.replace("/", "-"))
def test_solution_replayed_at_1mm_and_a_tenth_of_a_degree_touches_nothing_else(problem):
    scene = problem.scene()
    cache = KitchenCache()
    budget = TampBudget(seed=0)
    spec = EpisodeSpec(problem.instruction, scene, problem.ground_truth(DOMAIN), problem.robots, task=problem.task,
                       problem_id=problem.number)
    record = run_episode(RulesInterpreter(DOMAIN, KNOWLEDGE), spec, max_cp=3, budget=budget, cache=cache)
    assert record.success, record.failure_mode
    final = record.attempts[-1]
    result = solve(DOMAIN, final.problem_text, scene, budget, cache=cache)
    assert result.success and [str(s) for s in result.plan] == record.plan
    world = cache.world(scene)
    refs = [StepRef(i + 1, s.action, s.args) for i, s in enumerate(result.plan)]
    report = replay_solution(world, initial_state(world.model, scene), result.trajectories,
                             max_travel=0.001, angle_step=math.radians(0.1), steps=refs, exhaustive=True)
    assert report.ok, [v.comment for v in report.violations]
    assert report.checks == report.covered > 1000  # every configuration queried by the plain checker
