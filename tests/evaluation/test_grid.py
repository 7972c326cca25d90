"""The sweep's cross product, its seeds and the instruction wording of each sample."""

from __future__ import annotations

import pytest

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.errors import InputError
from vilain_tamp.evaluation.grid import SweepGrid, expand
from vilain_tamp.pipeline.methods import MethodSettings

RULES = MethodSettings()
VILAIN = MethodSettings(interpreter="vilain")


def test_the_grid_is_the_full_cross_product_in_key_order() -> None:
    grid = SweepGrid(tasks=("slice_food", "pick_and_place"), settings=(RULES, VILAIN), max_cps=(0, 3), icls=(0, 1),
                     samples=2, limit=2)
    jobs = expand(grid)
    assert len(jobs) == 2 * 2 * 2 * 2 * 2 * 2
    assert len({job.key for job in jobs}) == len(jobs)
    assert jobs[0].key.task == "pick_and_place"  # benchmark order, whatever order the flag gave
    assert [job.key.sort_key() for job in jobs] == sorted(job.key.sort_key() for job in jobs)
    assert all(job.settings.icl == job.key.icl for job in jobs)


def test_sample_k_uses_seed_s_plus_k_and_for_rules_the_kth_wording() -> None:
    problem = list_problems("slice_food")[0]
    wordings = [problem.instruction, *problem.paraphrases]
    samples = len(wordings) + 1
    jobs = expand(SweepGrid(tasks=("slice_food",), settings=(RULES, VILAIN), max_cps=(0,), icls=(0,),
                            samples=samples, seed=7, limit=1))
    rules = [job for job in jobs if job.key.interpreter == "rules"]
    assert [job.seed for job in rules] == [7 + k for k in range(samples)]
    assert [job.instruction for job in rules] == wordings + wordings[:1]  # cyclic
    assert [job.paraphrase for job in rules] == list(range(len(wordings))) + [0]
    model = [job for job in jobs if job.key.interpreter == "vilain"]
    assert {job.instruction for job in model} == {problem.instruction}
    assert [job.seed for job in model] == [7 + k for k in range(samples)]


def test_an_unknown_problem_number_is_bad_input() -> None:
    with pytest.raises(InputError, match="has no problem 42"):
        expand(SweepGrid(tasks=("slice_food",), settings=(RULES,), max_cps=(0,), icls=(0,), problems=(1, 42)))
