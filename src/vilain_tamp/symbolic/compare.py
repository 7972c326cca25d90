"""How close is a generated problem to the ground truth? Set scores for O, I and G.

ViLaIn is judged by the problems it writes: which objects it found, which initial facts and which
goal facts it stated, each as precision, recall and F1 against the ground-truth problem, and
whether the plan found for its problem also solves the ground-truth one (the paper's
"plan found but wrong goal" failure mode). Names are compared case-insensitively, as in PDDL.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Hashable, Iterable, Sequence, TypeVar

from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.logic import sorted_atoms
from vilain_tamp.symbolic.plans import PlanStep, PlanValidation, validate_plan
from vilain_tamp.symbolic.problem.value import Problem

T = TypeVar("T")


@dataclass(frozen=True)
class SetScore:
    """Precision, recall and F1 of a predicted set against a reference set.

    An empty prediction has precision 1 (it claims nothing false); an empty reference has
    recall 1 (nothing was missed); so two empty sets score 1 everywhere.
    """

    precision: float
    recall: float
    f1: float
    matched: list[str]
    missing: list[str]  # in the ground truth, not in the problem
    extra: list[str]  # in the problem, not in the ground truth

    @property
    def exact(self) -> bool:
        return not self.missing and not self.extra

    def to_dict(self) -> dict[str, Any]:
        return {
            "precision": round(self.precision, 6),
            "recall": round(self.recall, 6),
            "f1": round(self.f1, 6),
            "matched": self.matched,
            "missing": self.missing,
            "extra": self.extra,
        }


def score_sets(predicted: Iterable[T], reference: Iterable[T], key: Any, render: Any = str) -> SetScore:
    """Score two collections after mapping each element to a comparable `key`."""
    predicted_by_key: dict[Hashable, T] = {key(item): item for item in predicted}
    reference_by_key: dict[Hashable, T] = {key(item): item for item in reference}
    matched = [k for k in predicted_by_key if k in reference_by_key]
    precision = len(matched) / len(predicted_by_key) if predicted_by_key else 1.0
    recall = len(matched) / len(reference_by_key) if reference_by_key else 1.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0

    def names(keys: Iterable[Hashable], source: dict[Hashable, T]) -> list[str]:
        return sorted(render(source[k]) for k in keys)

    return SetScore(
        precision,
        recall,
        f1,
        matched=names(matched, predicted_by_key),
        missing=names((k for k in reference_by_key if k not in predicted_by_key), reference_by_key),
        extra=names((k for k in predicted_by_key if k not in reference_by_key), predicted_by_key),
    )


@dataclass(frozen=True)
class ProblemComparison:
    """A generated problem against its ground truth."""

    objects: SetScore
    object_type_mismatches: list[str]  # "apple: food (ground truth: item)"
    init: SetScore
    goal: SetScore
    plan_solves_ground_truth: bool | None  # None when no plan was given
    ground_truth_validation: PlanValidation | None

    @property
    def exact(self) -> bool:
        return self.objects.exact and not self.object_type_mismatches and self.init.exact and self.goal.exact

    def to_dict(self) -> dict[str, Any]:
        return {
            "objects": self.objects.to_dict(),
            "object_type_mismatches": self.object_type_mismatches,
            "init": self.init.to_dict(),
            "goal": self.goal.to_dict(),
            "exact": self.exact,
            "plan_solves_ground_truth": self.plan_solves_ground_truth,
            "ground_truth_validation": (
                self.ground_truth_validation.to_dict() if self.ground_truth_validation else None
            ),
        }


def compare_problems(
    problem: Problem,
    ground_truth: Problem,
    steps: Sequence[PlanStep] | None = None,
    domain: Domain | None = None,
) -> ProblemComparison:
    """Score objects, initial facts and goal facts; check `steps` (the plan found for `problem`)
    against the ground truth when given (with `domain`, default the built-in one)."""
    objects = score_sets(problem.objects, ground_truth.objects, key=str.lower)
    truth_types = {name.lower(): kind for name, kind in ground_truth.objects.items()}
    mismatches = [
        f"{name}: {kind} (ground truth: {truth_types[name.lower()]})"
        for name, kind in problem.objects.items()
        if name.lower() in truth_types and kind.lower() != truth_types[name.lower()].lower()
    ]
    init = score_sets(sorted_atoms(problem.init), sorted_atoms(ground_truth.init), key=lambda atom: atom.key())
    goal = score_sets(problem.goal, ground_truth.goal, key=lambda literal: literal.key())
    validation = None
    solves = None
    if steps is not None:
        validation = validate_plan(domain or load_domain(), ground_truth, list(steps))
        solves = validation.valid
    return ProblemComparison(objects, sorted(mismatches), init, goal, solves, validation)
