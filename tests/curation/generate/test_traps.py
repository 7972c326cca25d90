"""Each trap is built as spec.py builds it by hand, only where it applies, and is recorded."""

from __future__ import annotations

import numpy as np
import pytest

from vilain_tamp.benchmark.spec import B_BOT_OVER_PLATE2, FAR, NEAR
from vilain_tamp.curation.generate.params import GENERATED_TASKS, TRAPS, Params
from vilain_tamp.curation.generate.sample import sample_spec
from vilain_tamp.curation.generate.traps import APPLICABLE, BOX_ROW, CONFLICTS, draw_traps, parked_pose


def test_the_parked_pose_over_nears_plate2_is_the_benchmarks() -> None:
    assert parked_pose("b_bot", NEAR["plate2"]) == B_BOT_OVER_PLATE2
    assert parked_pose("a_bot", NEAR["plate"]) is not None
    assert parked_pose("a_bot", (0.42, 2.0)) is None  # out of reach


def test_a_problem_draws_at_most_two_traps_that_apply_and_go_together() -> None:
    params = Params("slice_food", 1, 0, traps=TRAPS)
    seen = set()
    for i in range(60):
        traps = draw_traps(np.random.default_rng(i), "slice_food", params)
        assert len(traps) <= 2 and set(traps) <= set(APPLICABLE["slice_food"])
        assert all(frozenset((a, b)) not in CONFLICTS for a in traps for b in traps if a != b)
        seen.update(traps)
    assert seen == set(APPLICABLE["slice_food"])
    assert draw_traps(np.random.default_rng(0), "slice_food", Params("slice_food", 1, 0)) == ()


def _drawn(task: str, trap: str, count: int = 40):
    params = Params(task, count, 0, foods=(1, 2), traps=(trap,))
    for i in range(count):
        drawn = sample_spec(task, 1, np.random.default_rng([0, i]), params)
        if drawn is not None and any(name == trap for name, _ in drawn.traps):
            yield drawn


@pytest.mark.parametrize("task", GENERATED_TASKS)
def test_each_applicable_trap_is_built_as_by_hand(task: str) -> None:
    for trap in APPLICABLE[task]:
        built = list(_drawn(task, trap))
        assert built, (task, trap)
        for drawn in built:
            spec = drawn.spec
            assert any(note.startswith(how) for note in spec.traps for name, how in drawn.traps if name == trap)
            placed = [g.strip("()").split() for g in spec.goal if g.startswith(("(At", "(Served"))]
            target = placed[0][-1] if placed else "cutting_board"  # the first food's target (slice_food: the board)
            if trap == "reach":
                assert spec.locations == FAR
            elif trap == "arm-collision":
                assert target in ("plate", "plate2") and len(spec.homes) == 1
            elif trap == "transit-obstacle":
                assert spec.obstacles[0] == BOX_ROW or spec.obstacles[0][0] == "wall_l"
            elif trap == "fit":
                assert target == "bowl" and "bowl" not in spec.sizes  # the kitchen's 16 cm bowl
            elif trap == "occupied":
                goal_foods = {literal.strip("()").split()[1] for literal in spec.goal}
                assert any(on == target for name, on, _, _ in spec.foods if name not in goal_foods)


def test_traps_the_task_has_no_use_for_are_not_drawn() -> None:
    assert not list(_drawn("slice_food", "fit")) and not list(_drawn("pick_obstacle_single", "arm-collision"))
