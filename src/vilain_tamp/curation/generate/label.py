"""Labelling a generated problem by planning it: feasible, needs_correction or infeasible.

* feasible: TAMP solves the ground truth, and the ground truth without its CanNotReach facts too
  (or that fails other than at the motion level);
* needs_correction: a plan verifies, but the ground truth without its CanNotReach facts (what a
  model writes that does not know the geometry) fails first at the motion level, or the ground
  truth itself needed the rules reviser's corrections before it verified;
* infeasible: no verified plan within the budget (after up to `max_cp` corrections), with the reason.

A single-arm problem (robots "?", pick_obstacle_single) is labelled with a_bot, then, if that has
no verified plan, with b_bot, as the benchmark's builder chooses its arm (`label_spec`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

from vilain_tamp.benchmark.dataset import LABELS  # noqa: F401  (the labels this module gives)
from vilain_tamp.benchmark.spec import ProblemSpec
from vilain_tamp.contract.budgets import WALL_CLOCK_LIMIT
from vilain_tamp.contract.failures import Failure
from vilain_tamp.contract.feedback import Feedback, FeedbackKind, FeedbackSource
from vilain_tamp.curation.build import ground_truth, verify
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.feedback import choose_reason, failed_action_sentence, reason_sentence
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.plans import PlanStep, validate_plan
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem
from vilain_tamp.tamp.solve import TampBudget, TampResult, solve
from vilain_tamp.world.scene.types import Scene

#: corrections by the rules reviser a ground truth may need before it counts as infeasible
MAX_CP = 2


@dataclass(frozen=True)
class Label:
    """The verdict on one problem, with what decided it."""

    label: str
    reason: str = ""
    #: failure kinds the ground truth itself needed correcting (rules reviser)
    corrections: tuple[str, ...] = ()
    #: the first motion failure of the ground truth without CanNotReach facts ("" if none)
    without_cannot_reach: str = ""
    plan: tuple[str, ...] = field(default=())
    #: CanNotReach facts a plan verified without them contradicts (dropped from the ground truth written)
    contradicted: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        data = {"label": self.label, "reason": self.reason, "corrections": list(self.corrections),
                "without_cannot_reach": self.without_cannot_reach, "plan": list(self.plan)}
        if self.contradicted:
            data["dropped_cannot_reach"] = list(self.contradicted)
        return data


def without_cannot_reach(problem: Problem) -> Problem:
    """The problem with every CanNotReach fact dropped."""
    init = frozenset(a for a in problem.init if a.predicate != "CanNotReach")
    return Problem(problem.name, problem.domain_name, problem.objects, init, problem.goal, problem.requirements)


def _why(result: TampResult) -> str:
    """Why TAMP failed, in one line: the source, the failure kind and the feedback's words for it
    (not the stage summary, which holds attempt counts)."""
    if result.feedback is None:
        return "TAMP failed without feedback"
    feedback = result.feedback
    kind = feedback.reason or feedback.kind
    if feedback.source is FeedbackSource.MOTION:
        text = _motion_words(feedback)
    else:
        lines = [line.strip() for line in feedback.message.splitlines() if line.strip()]
        text = lines[0].split(". ")[0].rstrip(".") if lines else ""
    fallback = next((line for line in (feedback.summary or feedback.message).splitlines() if line.strip()), "")
    return f"{feedback.source}: {kind}: {text or fallback}" + _clock_note(result)


def _motion_words(feedback: Feedback) -> str:
    """The motion message's own sentences, built from the record's fields: which arm failed to do
    what, and the reason (or, for a finished plan the dense re-check rejected, its first violation)."""
    if feedback.kind is FeedbackKind.VALIDATION:
        first = feedback.failures[0].comment if feedback.failures else ""
        more = len(feedback.failures) - 1
        where = (f" in the '{feedback.failed_action}' action (step {feedback.failed_step})"
                 if feedback.failed_action is not None else "")
        return (f"The re-validation of the finished solution found a violation{where}: {first}".rstrip(".")
                + (f": ({more} more violation{'s' if more > 1 else ''} found.)" if more > 0 else ""))
    if feedback.failed_action is None:
        return ""
    robot = feedback.step_robot or feedback.robot
    step = StepRef(feedback.failed_step or 0, feedback.failed_action, ((robot,) if robot else ()) + feedback.objects)
    words = [failed_action_sentence(step).rstrip(".")]
    reason = _reason_failure(feedback)
    if reason is not None:
        words.append(reason_sentence(reason, step, feedback.collision).rstrip("."))
    if feedback.perceived:
        words[-1] += " Perceived poses: " + "; ".join(sentence for _, sentence in feedback.perceived)
    return ": ".join(words)


def _reason_failure(feedback: Feedback) -> Failure | None:
    """The failure the message's reason was chosen from: motion's choice among the failures of the
    decisive stages (those that name a stored moment), else the first of the reason's kind."""
    if feedback.reason is None:
        return None
    decisive = [f for f in feedback.failures if f.moment is not None] or list(feedback.failures)
    chosen = choose_reason(decisive)
    if chosen is not None and chosen.kind is feedback.reason:
        return chosen
    return next((f for f in feedback.failures if f.kind is feedback.reason), None)


def _clock_note(result: TampResult) -> str:
    """Said after a failure that the wall-clock safety limit, not a counted budget, decided (the
    motion search's or Fast Downward's): then, and only then, the label depends on the machine."""
    stats = result.stats
    if WALL_CLOCK_LIMIT in (stats.stop_reason, stats.planner_limit):
        return " (stopped by the wall-clock safety limit: this verdict depends on the machine)"
    return ""


def label_problem(domain: Domain, problem: Problem, scene: Scene, budget: TampBudget, instruction: str,
                  max_cp: int = MAX_CP) -> Label:
    """Plan the ground truth (correcting it with the rules reviser when the motion level refuses
    it), then its CanNotReach-free variant; see the module docstring for the labels."""
    result, corrections = verify(domain, problem, scene, instruction, max_cp, budget=budget)
    if not result.success:
        after = f"after correcting {', '.join(corrections)}: " if corrections else ""
        blocked = sorted(str(a) for a in problem.init if a.predicate == "CanNotReach" and a.args[1] != "knife")
        hint = f" (given {', '.join(blocked)})" if blocked and result.feedback and result.feedback.source is not FeedbackSource.MOTION else ""
        return Label("infeasible", after + _why(result) + hint, tuple(corrections))
    plan = tuple(str(step) for step in result.plan)
    if corrections:
        return Label("needs_correction", "the ground truth itself failed first at the motion level: "
                     + ", ".join(corrections), tuple(corrections), plan=plan)
    bare = without_cannot_reach(problem)
    if bare.init == problem.init:
        return Label("feasible", "TAMP solves the ground truth (it has no CanNotReach facts)", plan=plan)
    stripped = solve(domain, write_problem(bare), scene, budget)
    if not stripped.success and stripped.feedback is not None and stripped.feedback.source is FeedbackSource.MOTION:
        first = _why(stripped)
        return Label("needs_correction", "without its CanNotReach facts the ground truth fails first at the motion "
                     f"level ({stripped.feedback.reason or stripped.feedback.kind})", without_cannot_reach=first, plan=plan)
    contradicted = contradicted_facts(domain, problem, stripped.plan) if stripped.success else ()
    return Label("feasible", "TAMP solves the ground truth, and also without its CanNotReach facts", plan=plan,
                 contradicted=contradicted)


def contradicted_facts(domain: Domain, problem: Problem, steps: Sequence[PlanStep]) -> tuple[str, ...]:
    """The CanNotReach facts of `problem` that `steps`, a plan verified without them, uses anyway.

    Why: a trap's CanNotReach fact is the generator's guess of what the geometry forbids (the arm
    under a parked one cannot reach the plate, say); a verified plan that makes exactly that move
    shows the guess wrong, and a ground truth keeping it would judge every plan that makes the
    move a wrong answer. Each is dropped from the ground truth written (`label_spec`)."""
    facts = set(problem.init)
    found: list[str] = []
    while True:
        check = validate_plan(domain, Problem(problem.name, problem.domain_name, problem.objects, frozenset(facts),
                                              problem.goal, problem.requirements), steps)
        blocking = [lit.atom for lit in check.unmet if not lit.positive and lit.atom.predicate == "CanNotReach"
                    and lit.atom in facts]
        if check.valid or not blocking:
            return tuple(found)
        for atom in blocking:
            facts.discard(atom)
            found.append(str(atom))


def without_facts(problem: Problem, facts: tuple[str, ...]) -> Problem:
    """`problem` with the named init facts dropped."""
    init = frozenset(a for a in problem.init if str(a) not in set(facts))
    return Problem(problem.name, problem.domain_name, problem.objects, init, problem.goal, problem.requirements)


#: the arms a single-arm problem is tried with, in this order (build.py's order)
SINGLE_ARMS = (("a_bot",), ("b_bot",))


def label_spec(domain: Domain, spec: ProblemSpec, scene: Scene, budget: TampBudget,
               max_cp: int = MAX_CP) -> tuple[Problem, tuple[str, ...] | None, Label]:
    """The ground truth of a spec, the arms it allows (None: both) and its label. A single-arm spec
    takes the first arm with a verified plan; with none, a_bot's problem and every arm's reason."""
    candidates = SINGLE_ARMS if spec.robots == ("?",) else (spec.robots,)
    tried: list[tuple[Problem, tuple[str, ...] | None, Label]] = []
    for robots in candidates:
        problem = ground_truth(spec, scene, robots)
        label = label_problem(domain, problem, scene, budget, spec.instructions[0], max_cp)
        if label.label != "infeasible":
            return without_facts(problem, label.contradicted), robots, label
        tried.append((problem, robots, label))
    problem, robots, label = tried[0]
    if len(tried) > 1:  # each of SINGLE_ARMS was tried, in its order
        reason = "; ".join(f"[{arm} only] {lab.reason}" for (_, _, lab), (arm,) in zip(tried, SINGLE_ARMS))
        label = Label("infeasible", reason, label.corrections)
    return problem, robots, label
