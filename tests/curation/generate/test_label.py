"""Every label of a generated problem holds when its written files are planned again: a feasible or
needs_correction problem has a verified plan, an infeasible one a failed search."""

from __future__ import annotations

import json
import os
from dataclasses import replace
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from vilain_tamp.benchmark.spec import PICK_OBSTACLE  # noqa: E402
from vilain_tamp.contract.feedback import FeedbackSource  # noqa: E402
from vilain_tamp.curation.build import scene_for, verify  # noqa: E402
from vilain_tamp.curation.generate.generator import budget_for, generate  # noqa: E402
from vilain_tamp.curation.generate.label import LABELS, MAX_CP, label_spec, without_cannot_reach  # noqa: E402
from vilain_tamp.curation.generate.params import TRAPS, Params  # noqa: E402
from vilain_tamp.symbolic.domain import load_domain  # noqa: E402
from vilain_tamp.symbolic.problem import parse_problem, write_problem  # noqa: E402
from vilain_tamp.tamp.solve import solve  # noqa: E402
from vilain_tamp.world.scene.io import load  # noqa: E402

DOMAIN = load_domain()
#: four pick_and_place problems with traps whose labels are all three kinds
PARAMS = Params("pick_and_place", 4, 0, traps=TRAPS)


@pytest.fixture(scope="module")
def generated(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("generated")
    generate(PARAMS, out, render=False, workers=2)
    return out / PARAMS.task


def test_every_label_is_backed_by_planning_the_written_files(generated: Path) -> None:
    labels = []
    for directory in sorted(p for p in generated.iterdir() if p.is_dir()):
        meta = json.loads((directory / "generated.json").read_text(encoding="utf-8"))
        instruction = json.loads((directory / "instruction.json").read_text(encoding="utf-8"))
        assert meta["label"] == instruction["label"]
        labels.append(meta["label"])
        scene = load(directory / "scene.json")
        text = (directory / "problem.pddl").read_text(encoding="utf-8")
        problem = parse_problem(text, DOMAIN).problem
        budget = budget_for(Params.from_dict(meta["parameters"]))
        if meta["label"] == "infeasible":
            result, _ = verify(DOMAIN, problem, scene, instruction["instruction"], MAX_CP, budget=budget)
            assert not result.success and instruction["infeasible"] == meta["reason"]
        elif meta["corrections"]:  # needs_correction: the ground truth fails at the motion level, then is corrected
            first = solve(DOMAIN, text, scene, budget)
            assert not first.success and first.feedback.source is FeedbackSource.MOTION
            result, corrections = verify(DOMAIN, problem, scene, instruction["instruction"], MAX_CP, budget=budget)
            assert result.success and corrections == meta["corrections"] == instruction["ground_truth_needs_correction"]
        else:
            result = solve(DOMAIN, text, scene, budget)
            assert result.success and [str(step) for step in result.plan] == meta["plan"]
            bare = solve(DOMAIN, write_problem(without_cannot_reach(problem)), scene, budget)
            if meta["label"] == "needs_correction":
                assert not bare.success and bare.feedback.source is FeedbackSource.MOTION
            else:
                assert bare.success or bare.feedback.source is not FeedbackSource.MOTION
    assert set(labels) == set(LABELS)


def test_a_single_arm_problem_takes_the_first_arm_with_a_verified_plan() -> None:
    # pick_obstacle 6 on FAR: the target plate2 is only b_bot's, so a_bot alone has no plan
    spec = replace(PICK_OBSTACLE[5], task="pick_obstacle_single", robots=("?",))
    scene = scene_for(spec)
    problem, robots, label = label_spec(DOMAIN, spec, scene, budget_for(PARAMS))
    assert robots == ("b_bot",) and label.label != "infeasible"
    assert "a_bot" not in write_problem(problem).split("(:init")[0]


def test_a_cannot_reach_fact_a_verified_plan_uses_is_found_and_dropped() -> None:
    from vilain_tamp.benchmark.dataset import load_problem
    from vilain_tamp.curation.generate.label import contradicted_facts, without_facts
    from vilain_tamp.symbolic.logic import Atom
    from vilain_tamp.symbolic.planner import plan
    from vilain_tamp.symbolic.plans import validate_plan
    from vilain_tamp.symbolic.problem import Problem

    truth = load_problem("slice_and_serve", 1).ground_truth(DOMAIN)
    steps = plan(DOMAIN, truth).steps
    serve = next(s for s in steps if s.action == "serve_food")
    guessed = Atom("CanNotReach", (serve.args[0], serve.args[1], serve.args[3]))  # the move the plan makes
    posed = Problem(truth.name, truth.domain_name, truth.objects, truth.init | {guessed}, truth.goal, truth.requirements)
    assert not validate_plan(DOMAIN, posed, steps).valid
    assert contradicted_facts(DOMAIN, posed, steps) == (str(guessed),)
    assert contradicted_facts(DOMAIN, truth, steps) == ()  # the true facts stand
    assert validate_plan(DOMAIN, without_facts(posed, (str(guessed),)), steps).valid


def test_a_verdict_the_wall_clock_decided_says_so() -> None:
    from vilain_tamp.contract.stats import Stats
    from vilain_tamp.curation.generate.label import _why
    from vilain_tamp.symbolic import fd_exit_codes as fd
    from vilain_tamp.symbolic.planner import PlannerResult
    from vilain_tamp.tamp.solve import TampResult
    from vilain_tamp.tamp.task_feedback import task_planner_feedback

    feedback = task_planner_feedback(PlannerResult(fd.TIMEOUT, exit_meaning="stopped", limit=fd.WALL_CLOCK_LIMIT))
    clocked = TampResult(False, [], [], feedback, Stats(planner_status=fd.TIMEOUT, planner_limit=fd.WALL_CLOCK_LIMIT))
    assert _why(clocked).endswith("(stopped by the wall-clock safety limit: this verdict depends on the machine)")
    motion = TampResult(False, [], [], feedback, Stats(stage_attempts=1, stop_reason="wall_clock_limit"))
    assert "wall-clock safety limit" in _why(motion)
    counted = TampResult(False, [], [], feedback, Stats(stage_attempts=1, stop_reason="collision_queries", planner_limit=None))
    assert "wall-clock" not in _why(counted)


def test_a_motion_failure_is_said_in_the_messages_own_sentences() -> None:
    # pick_and_place 8 without its CanNotReach facts: the arm its plan chooses cannot reach (no_ik)
    from vilain_tamp.benchmark.dataset import load_problem
    from vilain_tamp.curation.generate.label import _why
    from vilain_tamp.tamp.solve import TampBudget

    benchmark = load_problem("pick_and_place", 8)
    result = solve(DOMAIN, write_problem(without_cannot_reach(benchmark.ground_truth(DOMAIN))), benchmark.scene(),
                   TampBudget())
    assert not result.success and result.feedback is not None and result.feedback.reason == "no_ik"
    why = _why(result)
    assert why.startswith("motion: no_ik: ")
    action, reason = why.removeprefix("motion: no_ik: ").split(": ", 1)
    lines = result.feedback.message.splitlines()
    assert f"During motion planning, {action}." in lines
    assert f"From the motion planner feedback, the reason for the action failure is because {reason}." in lines


def test_a_rejected_finished_plan_is_said_by_its_first_violation() -> None:
    from vilain_tamp.contract.failures import Failure
    from vilain_tamp.curation.generate.label import _motion_words
    from vilain_tamp.motion.containers import StepRef
    from vilain_tamp.motion.feedback import validation_feedback

    steps = [StepRef(1, "pick", ("a_bot", "apple", "tray")), StepRef(2, "place", ("a_bot", "apple", "plate"))]
    first = Failure(("plan", "place_2", "lower object"), "validation", "Collision between 'apple' and 'plate_wall'",
                    robot="a_bot", collisions=(("apple", "plate_wall"),), stage_type="Replay")
    second = Failure(("plan", "place_2", "retreat"), "validation", "jump of 0.4 rad", robot="a_bot", stage_type="Replay")
    assert _motion_words(validation_feedback([first, second], steps)) == (
        "The re-validation of the finished solution found a violation in the 'place' action (step 2): "
        "Collision between 'apple' and 'plate_wall': (1 more violation found.)")
    assert _motion_words(validation_feedback([first], steps[:1])) == (
        "The re-validation of the finished solution found a violation: Collision between 'apple' and 'plate_wall'")
