"""Every task draws problems the scene reader accepts, with goals and words of its kind, from the allowed shapes."""

from __future__ import annotations

import numpy as np
import pytest

from vilain_tamp.benchmark.catalogue import FOODS
from vilain_tamp.curation.build import scene_for
from vilain_tamp.curation.generate.generator import draw
from vilain_tamp.curation.generate.params import GENERATED_TASKS, TRAPS, Params
from vilain_tamp.curation.generate.sample import sample_spec

PREDICATES = {"pick_and_place": {"At"}, "pick_obstacle_dual": {"At"}, "pick_obstacle_single": {"At"},
              "slice_food": {"isSliced"}, "slice_and_serve": {"isSliced", "Served"}}


@pytest.mark.parametrize("task", GENERATED_TASKS)
def test_each_task_draws_readable_problems_of_its_kind(task: str) -> None:
    params = Params(task, 12, 4, foods=(1, 3), distractors=1, traps=TRAPS)
    for number in range(1, 13):
        drawn, scene, _ = draw(params, number)
        assert drawn is not None, scene  # the reader took one of the draws
        spec = drawn.spec
        assert {g.strip("()").split()[0] for g in spec.goal} == PREDICATES[task]
        assert len(set(spec.instructions)) == 3
        assert (spec.robots == ("?",)) == (task == "pick_obstacle_single")
        if task.startswith("pick_obstacle"):
            target = spec.goal[0].strip("()").split()[2]
            assert any(on == target for _, on, _, _ in spec.foods[1:])  # another food stands there
        assert len({f for f, _, _, _ in spec.foods}) == len(spec.foods) and any(o[0] == "box_1" for o in spec.obstacles)


def test_slice_and_serve_serves_one_or_two_foods_and_sometimes_together() -> None:
    params = Params("slice_and_serve", 40, 2, foods=(2, 2))
    served = []
    for i in range(40):
        drawn = sample_spec("slice_and_serve", 1, np.random.default_rng([2, i]), params)
        if drawn is not None:
            served.append([g for g in drawn.spec.goal if g.startswith("(Served")])
    assert {len(s) for s in served} == {1, 2}
    together = [s for s in served if len(s) == 2 and s[0].split()[-1] == s[1].split()[-1]]
    assert together and all(s[0].endswith("bowl)") for s in together)


def test_only_foods_of_the_allowed_shapes_are_drawn() -> None:
    params = Params("pick_and_place", 20, 1, foods=(2, 3), shapes=("capsule", "ellipsoid"), traps=TRAPS)
    for i in range(20):
        drawn = sample_spec("pick_and_place", 1, np.random.default_rng([1, i]), params)
        if drawn is not None:
            assert all(FOODS[name][0] in params.shapes for name, _, _, _ in drawn.spec.foods)
            scene_for(drawn.spec)


def test_the_same_generator_state_draws_the_same_problem() -> None:
    params = Params("slice_and_serve", 1, 5, traps=TRAPS)
    assert sample_spec("slice_and_serve", 1, np.random.default_rng([5, 1]), params) == \
        sample_spec("slice_and_serve", 1, np.random.default_rng([5, 1]), params)
