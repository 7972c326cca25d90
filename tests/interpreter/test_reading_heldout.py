"""The held-out check: phrasings the reader was not tuned on, read against the benchmark's scenes.

heldout_phrasings.py holds families of everyday phrasings written apart from the reader. Each
family is filled in for every benchmark problem it fits (the goal's food and target, the
obstacle, a spare item, the side a plate appears on in the camera image) and read by the rules
interpreter, as `run --interpreter rules --instruction ...` would. An outcome is right (the goal
is the ground truth's, plus the spare's place when the phrasing keeps it), refused (an
InstructionError: asked to rephrase) or wrong (any other goal: a misread). Target: at least 95%
right and no misread.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import pytest

from tests.interpreter.heldout_phrasings import HELD_OUT
from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.interpreter.rules.goal import InstructionError
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic import load_domain, load_knowledge, validate_problem
from vilain_tamp.world.camera_view import image_places

_MOVE_TASKS = ("pick_and_place", "pick_obstacle_dual", "pick_obstacle_single")


def _said(name: str) -> str:
    return {"cutting_board": "cutting board", "plate2": "second plate", "knife_holder": "knife holder",
            "bowl2": "second bowl"}.get(name, name)


def _on(place: str) -> str:
    return "in" if place.startswith("bowl") else "on"


@dataclass(frozen=True)
class Case:
    problem: str
    family: str
    text: str
    expected: tuple[str, ...]
    one_arm: bool


def _goal_parts(goal: list[str]) -> tuple[list[str], dict[str, str]]:
    """The goal's foods in order and where each goes (At or Served)."""
    foods: list[str] = []
    where: dict[str, str] = {}
    for literal in goal:
        name, *args = literal.strip("()").split()
        if name in ("At", "Served", "isSliced") and args[0] not in foods:
            foods.append(args[0])
        if name in ("At", "Served"):
            where[args[0]] = args[1]
    return foods, where


def _cases() -> list[Case]:
    cases = []
    for problem in list_problems():
        scene = problem.scene()
        goal = [str(literal) for literal in problem.ground_truth().goal]
        foods, where = _goal_parts(goal)
        on = {item.name: item.on for item in scene.items}
        kinds: list[str] = []
        slots: dict[str, str] = {"food": foods[0], "Food": foods[0].capitalize()}
        if problem.task in _MOVE_TASKS:
            place = where[foods[0]]
            kinds += ["move", "one-arm"]
            obstacle = next((name for name, at in on.items() if at == place), None)
            if obstacle is not None:
                kinds.append("obstacle")
                slots["obstacle"] = obstacle
            spare = next((name for name in on if name not in (foods[0], obstacle)), None)
            if spare is not None:
                kinds.append("keep")
                slots["spare"] = spare
        elif problem.task == "slice_food":
            kinds.append("slice")
        elif len(foods) == 1:
            kinds.append("serve")
        else:
            same = where[foods[0]] == where[foods[1]]
            kinds.append("together" if same else "serve2")
            slots.update(food2=foods[1], place2=_said(where[foods[1]]), on2=_on(where[foods[1]]))
        if foods[0] in where:
            place = where[foods[0]]
            slots.update(place=_said(place), on=_on(place))
            plates = [loc.name for loc in scene.locations if loc.kind == "plate"]
            if place in plates and len(plates) == 2:
                seen = image_places({loc.name: loc.centre for loc in scene.locations if loc.name in plates})
                other = next(name for name in plates if name != place)
                slots["side"] = "left" if seen[place].x < seen[other].x else "right"
        for kind in kinds:
            for family, template in HELD_OUT[kind].items():
                try:
                    text = template.format(**slots)
                except KeyError:
                    continue  # the family needs a slot this problem has not got
                expected = list(goal)
                if kind == "keep":
                    expected.append(f"(At {slots['spare']} {on[slots['spare']]})")
                cases.append(Case(problem.id, f"{kind}/{family}", text, tuple(sorted(expected)), kind == "one-arm"))
    return cases


def _outcome(interpreter: RulesInterpreter, domain, case: Case, problem) -> tuple[str, str]:
    observation = Observation(scene=problem.scene(), robots=problem.robots)
    try:
        result = interpreter.initial(case.text, observation, None)
    except InstructionError as error:
        return "refused", str(error)
    parsed = validate_problem(result.problem_text, domain, cross_check=False).problem
    got = tuple(sorted(str(literal) for literal in parsed.goal))
    robots = [name for name, kind in parsed.objects.items() if kind == "robot"]
    if got != case.expected:
        return "wrong", f"goal {' '.join(got)}"
    if case.one_arm and len(robots) != 1:
        return "wrong", f"arms {', '.join(robots)}"
    return "right", ""


@pytest.mark.slow
def test_held_out_phrasings_are_read_right_and_never_misread(capsys) -> None:
    domain = load_domain()
    interpreter = RulesInterpreter(domain, load_knowledge())
    problems = {problem.id: problem for problem in list_problems()}
    tally: Counter[str] = Counter()
    families: dict[str, Counter[str]] = {}
    lines = []
    for case in _cases():
        outcome, detail = _outcome(interpreter, domain, case, problems[case.problem])
        tally[outcome] += 1
        families.setdefault(case.family, Counter())[outcome] += 1
        if outcome != "right":
            lines.append(f"{outcome}: {case.problem} [{case.family}] {case.text!r}: {detail}")
    total = sum(tally.values())
    with capsys.disabled():
        print(f"\nheld-out phrasings: {total} instructions in {len(families)} families: {tally['right']} right, "
              f"{tally['refused']} refused, {tally['wrong']} wrong ({tally['right'] / total:.1%} right)")
        for line in lines:
            print("  " + line)
    assert tally["wrong"] == 0, "\n".join(line for line in lines if line.startswith("wrong"))
    assert tally["right"] / total >= 0.95
