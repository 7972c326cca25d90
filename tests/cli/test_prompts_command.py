"""`vilain-tamp prompts show`: each estimator's prompt, rendered without a model.

The paper (IV-A, V-A) fixes what each is given: the object estimator the object characteristics;
the initial-state and goal estimators, the reviser and the baseline the predicate and action
descriptions of the domain knowledge.
"""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from vilain_tamp.cli import main
from vilain_tamp.interpreter.vilain.estimators.prompting import describe_actions, describe_predicates
from vilain_tamp.symbolic import load_domain, load_knowledge


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as leaving:  # argparse errors
            code = int(leaving.code or 0)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def descriptions() -> tuple[str, str]:
    domain, knowledge = load_domain(), load_knowledge()
    return describe_predicates(domain, knowledge), describe_actions(domain, knowledge)


@pytest.mark.parametrize("estimator", ["initial_state", "goal", "reviser", "baseline"])
def test_every_estimator_but_the_detector_gets_predicate_and_action_descriptions(estimator, descriptions):
    code, out, err = run("prompts", "show", "--task", "slice_and_serve", "--problem", "6", "--estimator", estimator)
    assert code == 0, err
    predicates, actions = descriptions
    sections = out.split("===== ")[1:]
    assert sections and all(predicates in part and actions in part for part in sections)
    assert "Slice the carrot and serve it on the second plate." in out
    if estimator != "reviser":
        assert "stand-in: " in out and "ground-truth objects" in out


def test_the_detector_prompt_lists_the_object_characteristics():
    code, out, _ = run("prompts", "show", "--task", "slice_and_serve", "--problem", "6", "--estimator", "objects")
    assert code == 0
    assert "- carrot: carrot is a long orange vegetable." in out and "(sent with the camera image)" in out


def test_all_prompts_as_json_with_sizes_and_template_hashes():
    code, out, _ = run("prompts", "show", "--task", "pick_and_place", "--problem", "1", "--json")
    assert code == 0
    prompts = json.loads(out)["prompts"]
    assert [p["purpose"] for p in prompts] == ["object_estimator", "initial_state_estimator", "goal_estimator",
                                               "reviser", "baseline_planner", "baseline_reviser"]
    for prompt in prompts:
        assert prompt["tokens_estimate"] == prompt["chars"] // 4 > 100
        assert all(len(digest) == 12 for digest in prompt["templates"].values())
    goal = next(p for p in prompts if p["purpose"] == "goal_estimator")
    assert "(At " in goal["user"].split("Initial state:")[1]  # the ground-truth initial state stands in


def test_in_context_examples_are_shown_and_named():
    code, out, _ = run("prompts", "show", "--task", "pick_and_place", "--problem", "1", "--estimator", "goal",
                       "--icl", "1")
    assert code == 0
    assert "Examples from other problems of the same task" in out and "example_goal@" in out


def test_a_bad_estimator_name_is_one_line_and_exit_2():
    code, out, err = run("prompts", "show", "--task", "slice_and_serve", "--problem", "6", "--estimator", "planner")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "planner" in err


def test_a_missing_problem_is_one_line_and_exit_2():
    code, _, err = run("prompts", "show", "--task", "slice_and_serve", "--problem", "99")
    assert code == 2 and len(err.strip().splitlines()) == 1


def test_objects_that_share_a_label_are_told_their_place_from_the_left(capsys):
    from vilain_tamp.cli import main

    assert main(["prompts", "show", "--task", "slice_and_serve", "--problem", "6", "--estimator", "goal"]) == 0
    out = capsys.readouterr().out
    assert "- plate - location (the first plate from the left in the image)" in out
    assert "- plate2 - location (the second plate from the left in the image)" in out
    assert main(["prompts", "show", "--task", "slice_and_serve", "--problem", "6", "--estimator", "baseline"]) == 0
    assert "It is the second plate from the left in the image." in capsys.readouterr().out


def test_the_authors_style_is_shown_too():
    code, out, err = run("prompts", "show", "--task", "slice_and_serve", "--problem", "6", "--prompt-style", "authors")
    assert code == 0, err
    sections = {part.split(" ", 1)[0]: part for part in out.split("===== ")[1:]}
    assert "bbox_2d" in sections["objects"]  # the authors' detector, Qwen2.5-VL, answers in its own form
    for estimator in ("initial_state", "goal", "reviser"):
        assert "step by step" in sections[estimator] and "(:action pick" in sections[estimator]
        assert "(none: one user turn)" in sections[estimator]
    assert "- tray: [" in sections["initial_state"] and "pixels of the 1280 x 720 image" in sections["initial_state"]
    assert "project's style only" in sections["baseline"]
