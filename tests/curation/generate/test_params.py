"""dataset generate's parameters: the comma lists read strictly, stored and read back, checked at the door."""

from __future__ import annotations

import pytest

from vilain_tamp.curation.generate.params import LABEL_QUERIES, SHAPES, TRAPS, Params, check_params, names_list
from vilain_tamp.errors import InputError


def test_names_lists_keep_the_known_order_and_take_all() -> None:
    assert names_list("sphere, capsule,sphere", SHAPES, "--shapes") == ("capsule", "sphere")
    assert names_list("all", TRAPS, "--traps") == TRAPS
    with pytest.raises(InputError, match=r"--traps: unknown name 'lava' \(expected a comma list of reach, "):
        names_list("reach,lava", TRAPS, "--traps")
    with pytest.raises(InputError, match="--shapes expects a comma list"):
        names_list(" , ", SHAPES, "--shapes")


def test_parameters_round_trip_and_the_pool_follows_the_shapes() -> None:
    params = Params("slice_and_serve", 3, 9, (1, 2), 1, 5.0, ("sphere",), ("fit", "occupied"), True, 70_000)
    assert Params.from_dict(params.to_dict()) == params
    assert params.food_pool() == ["apple", "orange"]
    older = {k: v for k, v in params.to_dict().items() if k != "motion_queries"}  # written before the counted budget
    assert Params.from_dict(older).motion_queries == LABEL_QUERIES


def test_the_labelling_budget_is_counted_with_the_seconds_as_its_safety_limit() -> None:
    from vilain_tamp.curation.generate.generator import budget_for

    budget = budget_for(Params("pick_and_place", 1, 0, motion_s=42.0, motion_queries=1_234))
    assert (budget.motion_queries, budget.motion_time_s) == (1_234, 42.0)


@pytest.mark.parametrize("params, message", [
    (Params("cook_dinner", 1, 0), "--task: no task 'cook_dinner'"),
    (Params("pick_and_place", 1, 0, foods=(3, 1)), "--foods must be MIN..MAX"),
    (Params("pick_and_place", 1, 0, shapes=("cube",)), "--shapes: expected a comma list"),
    (Params("pick_and_place", 1, 0, traps=("lava",)), "--traps: unknown 'lava'"),
    (Params("pick_and_place", 1, 0, foods=(1, 3), shapes=("sphere",)), "leaves 2 foods"),
    (Params("pick_and_place", 1, 0, motion_queries=0), "--motion-queries must be at least 1"),
])
def test_requests_the_generator_cannot_serve_are_refused(params: Params, message: str) -> None:
    with pytest.raises(InputError, match=message):
        check_params(params)
