"""A revised plan that keeps the first actions resumes the earlier search there (tamp/solve.py
PrefixStore), and answers exactly as a search of the whole plan from scratch does.

On pick_and_place/12's kitchen (b_bot reaches both plates): the same pick, then the place moved
from one plate to the other; once where the resumed search succeeds after the prefix, once where
it must choose another grasp (the search of the whole plan is run instead).
"""

from __future__ import annotations

import pytest

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.tamp.solve import KitchenCache, PrefixStore, TampBudget, TampResult, realise_plan

PICK = PlanStep("pick", ("b_bot", "apple", "tray"))


@pytest.fixture(scope="module")
def scene():
    return next(p for p in list_problems() if p.id == "pick_and_place/12").scene()


def motions(result: TampResult) -> list[tuple[tuple[str, ...], str, list[list[float]]]]:
    return [(s.stage_path, s.kind, [q.tolist() for q in s.waypoints]) for s in result.trajectories]


def same_answer(resumed: TampResult, scratch: TampResult) -> None:
    assert resumed.success == scratch.success and resumed.plan == scratch.plan
    assert motions(resumed) == motions(scratch)
    assert resumed.feedback == scratch.feedback
    assert resumed.stats.stage_attempts == scratch.stats.stage_attempts
    assert resumed.stats.collision_queries == scratch.stats.collision_queries


def rounds(scene, first_plate: str, revised_plate: str) -> tuple[TampResult, TampResult, TampResult]:
    """The first round, its revision planned after it (one store of checkpoints, as an episode
    has), and the revision planned alone."""
    cache, rounds = KitchenCache(), PrefixStore()
    first = realise_plan([PICK, PlanStep("place", ("b_bot", "apple", first_plate))], scene, TampBudget(), cache=cache,
                         prefixes=rounds)
    revised = [PICK, PlanStep("place", ("b_bot", "apple", revised_plate))]
    resumed = realise_plan(revised, scene, TampBudget(), cache=cache, prefixes=rounds)
    return first, resumed, realise_plan(revised, scene, TampBudget(), cache=cache)


def test_a_revision_keeping_the_pick_resumes_after_it_and_answers_as_from_scratch(scene):
    first, resumed, scratch = rounds(scene, "plate", "plate2")
    assert not first.success and resumed.success
    assert [a.calls for a in resumed.stats.actions] == [0, 1]  # the pick was not searched again
    assert [a.calls for a in scratch.stats.actions] == [1, 1]
    same_answer(resumed, scratch)


def test_a_revision_that_needs_another_grasp_is_searched_whole(scene):
    first, resumed, scratch = rounds(scene, "plate2", "plate")
    assert first.success and not resumed.success
    assert resumed.stats.actions[0].calls == 1  # the whole plan was searched
    same_answer(resumed, scratch)


def test_another_seed_or_no_store_does_not_resume(scene):
    cache, rounds = KitchenCache(), PrefixStore()
    realise_plan([PICK, PlanStep("place", ("b_bot", "apple", "plate"))], scene, TampBudget(), cache=cache,
                 prefixes=rounds)
    revised = [PICK, PlanStep("place", ("b_bot", "apple", "plate2"))]
    other_seed = realise_plan(revised, scene, TampBudget(seed=1), cache=cache, prefixes=rounds)
    alone = realise_plan(revised, scene, TampBudget(), cache=cache)
    assert other_seed.stats.actions[0].calls == 1 and alone.stats.actions[0].calls == 1
