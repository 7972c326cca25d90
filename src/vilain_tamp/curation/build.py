"""Write the benchmark files from `spec.py`: scene, ground-truth problem, instruction, boxes.

Ground truth comes from the scenes through the grounding module (objects, facts and the true
CanNotReach set); every problem is checked on the way: Fast Downward must solve it and the
TAMP module must realise the plan. Run `python -m vilain_tamp.curation.build` after changing
the specs (it needs a GL library for the boxes).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from vilain_tamp.benchmark.catalogue import scene_dict
from vilain_tamp.benchmark.dataset import benchmark_dir
from vilain_tamp.benchmark.spec import ProblemSpec, all_specs
from vilain_tamp.contract.failures import PLACEMENT_KINDS, FailureKind
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.interpreter.base import Proposal
from vilain_tamp.interpreter.corrective import Policy, corrective_loop
from vilain_tamp.interpreter.rules.interpreter import RulesInterpreter
from vilain_tamp.perception.observation import Observation
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem
from vilain_tamp.tamp.reachability import ground_truth_problem
from vilain_tamp.tamp.solve import TampBudget, TampResult, solve
from vilain_tamp.world.scene.io import dumps
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import Scene


def goal_literals(goal: tuple[str, ...]) -> tuple[Literal, ...]:
    """'(At apple plate)' -> Literal; the specs are ours, so a simple split is enough."""
    out = []
    for text in goal:
        words = text.strip("()").split()
        out.append(Literal(Atom(words[0], tuple(words[1:]))))
    return tuple(out)


def scene_for(spec: ProblemSpec) -> Scene:
    task = "pick_obstacle" if spec.task.startswith("pick_obstacle") else spec.task
    name = f"{task}_{spec.number:02d}"
    foods = ", ".join(f"{f} on the {on}" for f, on, _, _ in spec.foods)
    return parse(scene_dict(name, f"{spec.task} problem {spec.number}: {foods}.", spec.locations, list(spec.foods),
                            spec.obstacles, spec.homes, spec.sizes), name)


def ground_truth(spec: ProblemSpec, scene: Scene, robots: tuple[str, ...] | None) -> Problem:
    """The ground-truth problem of a spec in its scene: the grounded facts, with the true CanNotReach set."""
    name = f"{spec.task}_{spec.number:02d}"
    return ground_truth_problem(scene, goal_literals(spec.goal), name=name, robots=robots)


def _motion_feedback(feedback: Feedback) -> bool:
    return feedback.source == FeedbackSource.MOTION


#: a ground truth is corrected for what the motion level refuses, and only for that; every
#: revision is planned (a problem is built once, not in a hurry) until one changes nothing
GROUND_TRUTH = Policy("ground_truth", reuse_results=False, max_returns=None, same_failure_limit=None,
                      revises=_motion_feedback)


def verify(domain: Domain, problem: Problem, scene: Scene, instruction: str, max_cp: int = 3,
           budget: TampBudget | None = None) -> tuple[TampResult, list[FailureKind | FeedbackKind]]:
    """Is there a verified plan for the problem as posed? TAMP on the ground truth, then, if the
    motion level refuses it, up to `max_cp` corrections by the rules reviser, in the corrective
    loop under the `GROUND_TRUTH` policy (a problem whose ground truth needs a correction is a
    trap, not an error). Returns the last result and the failure kinds that needed correcting.
    `budget`: each TAMP call's (default: TampBudget's)."""
    budget = budget or TampBudget()
    text = write_problem(problem)
    rules = RulesInterpreter(domain)
    context = rules.resume(instruction, Observation(), None, text)  # motion feedback needs no scene names
    loop = corrective_loop(rules, context, Proposal(problem_text=text),
                           lambda proposal: solve(domain, proposal.problem_text or "", scene, budget), max_cp,
                           policy=GROUND_TRUTH, key=lambda proposal: proposal.problem_text)  # written canonically
    corrections = [done.result.feedback.reason or done.result.feedback.kind
                   for done in loop.rounds[:-1] if done.result.feedback is not None]
    return loop.result, corrections


def build_one(spec: ProblemSpec, out: Path, render: bool = True) -> dict:
    domain = load_domain()
    scene = scene_for(spec)
    candidates = [("a_bot",), ("b_bot",)] if spec.robots == ("?",) else [spec.robots]
    report: dict = {"id": f"{spec.task}/{spec.number:02d}"}
    errors = []
    for robots in candidates:
        problem = ground_truth(spec, scene, robots)
        result, corrections = verify(domain, problem, scene, spec.instructions[0])
        if result.success or spec.infeasible:
            break
        arms = ", ".join(robots) if robots else "both arms"
        errors.append(f"[{arms}] " + (result.feedback.message if result.feedback else "failed"))
    else:
        report["error"] = " / ".join(errors)
        return report
    if spec.infeasible and (result.success or result.feedback is None or (result.feedback.reason not in PLACEMENT_KINDS and result.feedback.kind is not FeedbackKind.UNSOLVABLE)):
        why = "TAMP verified a plan" if result.success else f"TAMP failed for another reason ({result.feedback and result.feedback.reason})"
        report["error"] = f"posed as infeasible ({spec.infeasible}) but {why}"
        return report
    directory = out / spec.task / f"{spec.number:02d}"
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "scene.json").write_text(dumps(scene), encoding="utf-8")
    (directory / "problem.pddl").write_text(write_problem(problem), encoding="utf-8")
    meta = {"task": spec.task, "problem": spec.number, "instruction": spec.instructions[0],
            "paraphrases": list(spec.instructions[1:]), "robots": list(robots) if robots else None,
            "traps": list(spec.traps), "feasible": not spec.infeasible}
    if corrections:  # the ground truth itself fails first at the motion level, with these kinds
        meta["ground_truth_needs_correction"] = corrections
    if spec.infeasible:
        meta["infeasible"] = spec.infeasible
    (directory / "instruction.json").write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    if render:
        from vilain_tamp.world.camera import render as render_scene, save_boxes
        from vilain_tamp.world.model.kitchen import build_model
        from vilain_tamp.world.state import initial_state

        model = build_model(scene)
        observation = render_scene(model, initial_state(model, scene))
        save_boxes(observation.boxes, directory / "boxes.json")
    report.update(plan_length=len(result.plan), robots=robots, tamp_s=result.stats.total_s, corrections=corrections,
                  **({"infeasible": spec.infeasible} if spec.infeasible else {}))
    return report


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else benchmark_dir()
    failures = 0
    for spec in all_specs():
        report = build_one(spec, out)
        print(json.dumps(report))
        failures += "error" in report
    return 1 if failures else 0


if __name__ == "__main__":
    raise SystemExit(main())
