"""The benchmark's files: counts, ground truth regenerated from the scenes, solvable and realisable."""

import json

import pytest

from vilain_tamp.benchmark.dataset import TASKS, list_problems, load_problem
from vilain_tamp.benchmark.spec import all_specs
from vilain_tamp.curation.build import ground_truth, scene_for, verify
from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.problem import write_problem
from vilain_tamp.world.scene.io import to_dict

DOMAIN = load_domain()
PROBLEMS = list_problems()


def test_five_tasks_with_the_papers_problem_counts():
    counts = {task: len(list_problems(task)) for task in TASKS}
    assert counts == {"pick_and_place": 13, "pick_obstacle_dual": 9, "pick_obstacle_single": 9,
                      "slice_food": 12, "slice_and_serve": 15}
    single = list_problems("pick_obstacle_single")
    dual = list_problems("pick_obstacle_dual")
    assert all(p.robots and len(p.robots) == 1 for p in single)
    for s, d in zip(single, dual):  # the same scenes, one arm allowed
        assert to_dict(s.scene())["items"] == to_dict(d.scene())["items"]


def test_problems_vary_foods_and_carry_traps():
    foods = {i.name for p in PROBLEMS for i in p.scene().items if i.kind == "food"}
    assert len(foods) >= 7
    traps = {t for p in PROBLEMS for t in p.traps}
    assert {"knife out of a_bot's reach", "target location occupied", "one arm only", "two foods"} <= traps
    assert any("only" in t and "can take" in t for t in traps)
    for p in PROBLEMS:
        assert p.instruction and len(p.paraphrases) >= 2


@pytest.mark.parametrize("spec", all_specs(), ids=lambda s: f"{s.task}-{s.number:02d}")
def test_ground_truth_is_regenerated_from_the_scene(spec):
    """The stored problem is exactly what grounding computes from the stored scene (CanNotReach included)."""
    problem = load_problem(spec.task, spec.number)
    scene = problem.scene()
    assert to_dict(scene) == to_dict(scene_for(spec))
    assert write_problem(ground_truth(spec, scene, problem.robots)) == problem.problem_path.read_text()
    if spec.task.startswith("slice"):
        assert "(CanNotReach a_bot knife knife_holder)" in problem.problem_path.read_text()


@pytest.mark.parametrize("problem", PROBLEMS, ids=lambda p: p.id.replace("/", "-"))
def test_ground_truth_solves_and_its_plan_is_realised(problem):
    result, corrections = verify(DOMAIN, problem.ground_truth(DOMAIN), problem.scene(), problem.instruction)
    if problem.infeasible:  # posed as instructed, refused by the geometry: no plan may be verified
        assert not result.success and result.feedback is not None
        return
    assert result.success, result.feedback and result.feedback.render()
    assert tuple(corrections) == problem.needs_correction  # the traps the ground truth itself meets
    if problem.robots:
        assert all(step.args[0] in problem.robots for step in result.plan if step.args)


def test_boxes_list_every_object_inside_the_image():
    for problem in PROBLEMS[::7]:
        boxes = json.loads(problem.boxes_path.read_text())
        labels = {label for label, _ in boxes}
        scene = problem.scene()
        assert {i.name for i in scene.items} <= labels
        assert {"a_bot", "b_bot", "tray", "cutting_board"} <= labels
        for _, (x0, y0, x1, y1) in boxes:
            assert 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1


def test_unknown_task_or_problem_is_a_clear_input_error():
    with pytest.raises(InputError, match="no task 'cooking'"):
        list_problems("cooking")
    with pytest.raises(InputError, match="no problem 14"):
        load_problem("pick_and_place", 14)
