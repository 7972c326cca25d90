"""`vilain-tamp prompts show`: every estimator's prompt for a benchmark problem, without a model.

So the prompts can be read (and their size measured) before money is spent on them. The
estimators render their own prompts, so what is printed is what would be sent; where a prompt
needs an earlier model answer (the objects and boxes for the initial state, the initial state for
the goal, a first problem or plan and its feedback for the revisers), the problem's ground truth
from the benchmark files stands in for it, and the output says so.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping

from vilain_tamp.cli.arguments import MAX_ROUNDS, count, path_text

if TYPE_CHECKING:  # the heavy modules are imported only when the command runs
    from vilain_tamp.benchmark.dataset import BenchmarkProblem
    from vilain_tamp.interpreter.vilain.estimators.objects import ObjectEstimate, ObjectEstimator

ESTIMATORS = ("objects", "initial_state", "goal", "reviser", "baseline")
CHARS_PER_TOKEN = 4  # a rough rule for English and PDDL text; images are not counted
FEEDBACK_STAND_IN = ("(stand-in: the failure feedback of the failed attempt goes here: the failed stages with "
                     "their comments, the plan with [FAILURE] on the failed step, and the message naming the "
                     "action, arm, objects and reason)")


@dataclass(frozen=True)
class ShownPrompt:
    """One request's messages as an estimator renders them, and what stood in for earlier answers."""

    estimator: str
    purpose: str
    templates: dict[str, str]  # name -> hash, as the call records them
    system: str
    user: str
    image: bool
    stand_in: str

    @property
    def chars(self) -> int:
        return len(self.system) + len(self.user)

    def to_dict(self) -> dict[str, Any]:
        return {"estimator": self.estimator, "purpose": self.purpose, "templates": self.templates,
                "system": self.system, "user": self.user, "image": self.image, "stand_in": self.stand_in,
                "chars": self.chars, "tokens_estimate": self.chars // CHARS_PER_TOKEN}


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("prompts", help="show the prompts each estimator would send, without a model",
                                   description="The prompts of ViLaIn's estimators, its reviser and the baseline.")
    sub = parser.add_subparsers(dest="prompts_command", metavar="{show}")
    show = sub.add_parser(
        "show", help="print each estimator's rendered prompt for a benchmark problem",
        description="Print the prompt (system and user turn) of each estimator for a benchmark problem, with the "
        "predicate and action descriptions, without calling a model. Answers of earlier stages are replaced by the "
        "problem's ground truth (objects, boxes, initial state, plan), as the output says. Sizes are characters and "
        f"a rough token estimate (characters/{CHARS_PER_TOKEN}, the image not counted).")
    show.add_argument("--task", required=True, help="benchmark task (see `vilain-tamp dataset list`)")
    show.add_argument("--problem", required=True, type=count(1), metavar="N", help="problem number within the task")
    show.add_argument("--estimator", choices=ESTIMATORS, help="only this one (default: all)")
    show.add_argument("--icl", type=count(0, MAX_ROUNDS), default=0, metavar="N",
                      help="in-context examples from other problems of the task, as `run --icl N` shows them")
    show.add_argument("--benchmark", metavar="DIR", type=path_text, help="read the problem from this benchmark directory")
    show.add_argument("--prompt-style", choices=("project", "authors"), default="project",
                      help="the project's prompts (default) or the authors' style, as `run --prompt-style` asks")
    show.add_argument("--box-format", choices=("normalised", "qwen", "auto"),
                      help="the detector's answer form, as `run --box-format` (default: by the style)")
    show.add_argument("--json", action="store_true", help="print JSON (with chars and tokens_estimate per prompt)")
    show.set_defaults(func=run_show)
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def run_show(args: argparse.Namespace) -> int:
    from vilain_tamp.benchmark.dataset import load_problem

    problem = load_problem(args.task, args.problem, args.benchmark)
    wanted = (args.estimator,) if args.estimator else ESTIMATORS
    shown = [prompt for name in wanted
             for prompt in _prompts(name, problem, args.icl, args.prompt_style, args.box_format)]
    if args.json:
        print(json.dumps({"task": problem.task, "problem": problem.number, "prompts": [p.to_dict() for p in shown]},
                         indent=2))
        return 0
    print(f"Prompts for {problem.id} ({args.prompt_style} style): {problem.instruction}")
    print(f"(no model is called; sizes are characters and ~tokens = characters/{CHARS_PER_TOKEN}, a rough estimate "
          "that leaves out the image)")
    for prompt in shown:
        templates = ", ".join(f"{name}@{digest}" for name, digest in prompt.templates.items())
        print(f"\n===== {prompt.estimator} ({prompt.purpose}): {prompt.chars} chars, "
              f"~{prompt.chars // CHARS_PER_TOKEN} tokens =====")
        print(f"templates: {templates}")
        if prompt.stand_in:
            print(f"stand-in: {prompt.stand_in}")
        print("--- system ---\n" + (prompt.system.rstrip() or "(none: one user turn)"))
        print("--- user" + (" (sent with the camera image) ---" if prompt.image else " ---") + "\n" + prompt.user.rstrip())
    return 0


def _prompts(name: str, problem: BenchmarkProblem, icl: int, style: str = "project",
             box_format: str | None = None) -> list[ShownPrompt]:
    """The prompts of one estimator, rendered by the estimator itself from the ground-truth stand-ins."""
    from dataclasses import replace

    from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
    from vilain_tamp.interpreter.base import History
    from vilain_tamp.interpreter.baseline import BaselinePlanner
    from vilain_tamp.interpreter.vilain.answers.pddl import init_text
    from vilain_tamp.interpreter.vilain.estimators.prompting import render, template_versions
    from vilain_tamp.interpreter.vilain.interpreter import ViLaInInterpreter
    from vilain_tamp.models.scripted import ScriptedModel
    from vilain_tamp.perception.observation import Observation
    from vilain_tamp.pipeline.icl import icl_pairs
    from vilain_tamp.symbolic.domain import load_domain
    from vilain_tamp.symbolic.knowledge import load_knowledge
    from vilain_tamp.symbolic.problem.writer import write_problem
    from vilain_tamp.world.camera import DEFAULT_SIZE

    domain, knowledge = load_domain(), load_knowledge()
    truth = problem.ground_truth(domain)
    examples = icl_pairs(problem.task, problem.number, icl, domain,
                         benchmark=str(problem.directory.parent.parent)) if icl else []
    model = ScriptedModel([])  # never asked: only the prompts are rendered
    boxes = _boxes(problem)
    fixed_boxes = dict(problem.observation_fixed_boxes) if problem.observation else boxes
    vilain = ViLaInInterpreter(model, domain=domain, knowledge=knowledge, model_name="none",
                               icl_examples=[(i, p) for i, p, _ in examples], prompt_style=style,
                               box_format=box_format, fixed_boxes=fixed_boxes)
    size = problem.observation_size if problem.observation else None
    objects = replace(_ground_truth_objects(vilain.objects, truth.objects, boxes), image_size=size or DEFAULT_SIZE)
    boxes_note = ("the object estimator's answer is replaced by the ground-truth objects of the problem, with the "
                  "boxes of its boxes.json for the detected ones")
    instruction = problem.instruction
    feedback = Feedback(FeedbackSource.MOTION, FeedbackKind.MOTION_FAILURE, "", "", FEEDBACK_STAND_IN)

    authors = style == "authors"  # the authors ask in one user turn: no system message

    def shown(estimator: str, purpose: str, templates: tuple[str, ...], system: str | None, user: str, image: bool,
              stand_in: str = "") -> ShownPrompt:
        return ShownPrompt(estimator, purpose, template_versions(templates), render(system) if system else "", user,
                           image, stand_in)

    if name == "objects":
        return [shown(name, "object_estimator", vilain.objects.templates, "object_estimator_system",
                      vilain.objects.prompt(knowledge), True)]
    if name == "initial_state":
        return [shown(name, "initial_state_estimator", vilain.initial_state.templates(),
                      None if authors else "initial_state_system", vilain.initial_state.prompt(objects, knowledge), True,
                      boxes_note + ("; the fixed objects' boxes are the photo's" if authors and problem.observation
                                    else ""))]
    if name == "goal":
        return [shown(name, "goal_estimator", vilain.goal.templates(), None if authors else "goal_system",
                      vilain.goal.prompt(instruction, objects.types, init_text(truth.init), knowledge, objects.places()), False,
                      boxes_note + "; the initial state shown is the ground-truth initial state")]
    if name == "reviser":
        user = vilain.reviser.prompt(instruction, knowledge, write_problem(truth), feedback, History())
        return [shown(name, "reviser", vilain.reviser.templates(History()), None if authors else "reviser_system", user,
                      False,
                      "the first problem is the ground-truth problem, the feedback a placeholder (real feedback "
                      "is some hundreds to a few thousand characters); later rounds add each earlier feedback "
                      "and revision")]
    from vilain_tamp.symbolic.planner import plan

    planner = BaselinePlanner(model, domain=domain, knowledge=knowledge, model_name="none", icl_examples=examples)
    steps = plan(domain, truth).steps
    context = planner.resume(instruction, Observation(), knowledge, objects, steps)
    if authors:
        boxes_note += "; the baseline asks in the project's style only"
    return [
        shown(name, "baseline_planner", ("baseline_planner_system", "baseline_planner")
              + (("examples_block", "example_plan") if examples else ()), "baseline_planner_system",
              planner.planner_prompt(instruction, objects, knowledge), False, boxes_note),
        shown(name, "baseline_reviser", ("baseline_planner_system", "baseline_reviser"), "baseline_planner_system",
              planner.revision_prompt(context, feedback, History()), False,
              boxes_note + "; the first plan is Fast Downward's plan for the ground-truth problem, the feedback a "
              "placeholder"),
    ]


def _boxes(problem: BenchmarkProblem) -> dict[str, tuple[float, float, float, float]]:
    try:
        entries = json.loads(problem.boxes_path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return {}
    boxes = {}
    for name, box in entries:
        x0, y0, x1, y1 = (float(v) for v in box)
        boxes[str(name)] = (x0, y0, x1, y1)
    return boxes


def _ground_truth_objects(estimator: ObjectEstimator, objects: Mapping[str, str],
                          boxes: Mapping[str, tuple[float, float, float, float]]) -> ObjectEstimate:
    """What the object estimator would answer if it were right: the fixed objects without boxes,
    the others with their ground-truth boxes and their label (`plate2` is a `plate`)."""
    import re

    from vilain_tamp.interpreter.vilain.estimators.objects import ROBOT_TYPE, ObjectEstimate, SceneObject, with_places

    fixed = set(estimator.fixed_locations)
    found = []
    for name, kind in objects.items():
        box = None if kind == ROBOT_TYPE or name in fixed else boxes.get(name)
        label = re.sub(r"_?\d+\Z", "", name) if box is not None else name
        found.append(SceneObject(name, label, kind, box))
    return ObjectEstimate(with_places(found), ["ground-truth objects stand in for the object estimator's answer"])
