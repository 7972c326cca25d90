"""After each action: do its symbolic effects hold in the world as observed?

The action's effects come from the domain (its add and delete lists, grounded with the step's
arguments). Those the world can show are judged: `At`, `Served` and `isSliced` as the planner's
end-state check judges goals (tamp/end_state.py, on the observed state); `Grasping` and
`Equipped` by the observed grasp (both fingers on the object), `isFixturing` / `isFixtured` by
the fixturing arm's fingers on the food or its slices, `HandEmpty` by fingers touching nothing.
Bookkeeping predicates (`isNotFree`, `CanNotReach`, ...) are not observable and not judged. A
contradicted effect is an `ExecutionFailure` record: the action, what was expected, what the
world shows.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

from vilain_tamp.contract.failures import FailureKind
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.execution.simulator import Simulator
from vilain_tamp.perception.belief import holder_by_touch
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.logic import Literal
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.tamp.end_state import goal_violations
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.state import WorldState

__all__ = ["ExecutionFailure", "effect_literals", "effect_violations", "goal_judgements", "judge"]

_JUDGED_BY_END_STATE = {"at", "served", "issliced"}


@dataclass
class ExecutionFailure:
    """Something execution found that the plan did not expect (kind `execution_failure`).

    A failed replan (`REPLAN_FAILED`) keeps the motion planner's own feedback from the observed
    state in `replan_feedback` (None when it gave none); the record writes it as
    `details.feedback`, where execution.json has always had it."""

    action: str  # the plan step, as text
    position: int  # 1-based position in the plan
    expected: str
    observed: str
    reason: FailureKind = FailureKind.EFFECT_VIOLATED  # or SKILL_END_NOT_REACHED, REPLAN_FAILED
    kind: str = "execution_failure"
    details: dict[str, Any] = field(default_factory=dict)  # free-form extras nobody decides by
    replan_feedback: Feedback | None = None

    def __post_init__(self) -> None:
        self.reason = FailureKind(self.reason)
        if self.replan_feedback is not None and not isinstance(self.replan_feedback, Feedback):
            raise TypeError(f"execution failure at step {self.position}: replan_feedback must be a Feedback, "
                            f"got {type(self.replan_feedback).__name__}")
        if self.replan_feedback is not None and self.reason is not FailureKind.REPLAN_FAILED:
            raise ValueError(f"execution failure at step {self.position}: only a failed replan has replan feedback "
                             f"(the reason is {self.reason})")
        if "feedback" in self.details:
            raise ValueError(f"execution failure at step {self.position}: details.feedback is written from "
                             "replan_feedback; give the replan's Feedback there")

    def written_details(self) -> dict[str, Any]:
        """`details` as the record writes them: a failed replan's feedback under `feedback`."""
        if self.reason is not FailureKind.REPLAN_FAILED:
            return dict(self.details)
        feedback = self.replan_feedback.to_dict() if self.replan_feedback is not None else None
        return {"feedback": feedback, **self.details}

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (an execution record's `failures`), with the keys it always had."""
        return {"action": self.action, "position": self.position, "expected": self.expected,
                "observed": self.observed, "reason": self.reason.value, "kind": self.kind,
                "details": self.written_details()}

    def message(self) -> str:
        return f"step {self.position} {self.action}: expected {self.expected}, observed {self.observed}"


def effect_literals(domain: Domain, step: PlanStep) -> list[Literal]:
    """The step's effects, grounded (KeyError for an action the domain lacks)."""
    schema = domain.action(step.action)
    if schema is None:
        raise KeyError(f"the domain has no action {step.action!r}")
    binding = schema.bind(tuple(step.args))
    return [effect.substitute(binding) for effect in schema.effects]


def _touch_judge(literal: Literal, state: WorldState, sim: Simulator) -> tuple[bool, str] | None:
    predicate = literal.atom.predicate.lower()
    args = tuple(a.lower() for a in literal.atom.args)
    if predicate in ("grasping", "equipped") and len(args) == 2:
        robot, obj = args
        holder = state.attached_to(obj) if state.is_present(obj) else None
        shown = f"the {obj} is held by {holder}" if holder else f"{robot} does not hold the {obj}"
        return holder == robot, shown
    if predicate in ("isfixturing", "isfixtured"):
        food = args[-1]
        names = [n for n in (food, slices_name(food)) if n in sim.present()]
        touched = {n: holder_by_touch(sim, n) for n in names}
        if predicate == "isfixturing":
            robot = args[0]
            ok = any(r == robot for r in touched.values())
            return ok, f"{robot}'s fingers {'hold' if ok else 'do not hold'} the {food} down"
        ok = any(r is not None for r in touched.values())
        return ok, f"the {food} is {'held down' if ok else 'held down by no arm'}"
    if predicate == "handempty" and len(args) == 1:
        robot = args[0]
        touching = sorted(n for n in sim.present() if any(sim.finger_contacts(robot, n)))
        return not touching, f"{robot}'s fingers touch " + (", ".join(touching) if touching else "nothing")
    return None


def judge(literal: Literal, state: WorldState, sim: Simulator) -> tuple[bool, str] | None:
    """(holds, what the world shows) for a literal execution can observe, else None."""
    predicate = literal.atom.predicate.lower()
    if predicate in _JUDGED_BY_END_STATE:
        positive = Literal(literal.atom, True)
        failures = goal_violations([positive], state)
        shown = (failures[0].world_shows or "") if failures else "it does"
        holds = not failures
        if predicate == "at" and holds:
            shown = f"the {literal.atom.args[0]} is on {literal.atom.args[1]}"
        return holds, shown
    judged = _touch_judge(literal, state, sim)
    return judged


def effect_violations(domain: Domain, step: PlanStep, position: int, state: WorldState,
                      sim: Simulator) -> tuple[list[ExecutionFailure], list[dict[str, Any]]]:
    """The effects of `step` the observed world contradicts, and every judgement made."""
    failures: list[ExecutionFailure] = []
    checks: list[dict[str, Any]] = []
    for literal in effect_literals(domain, step):
        judged = judge(literal, state, sim)
        if judged is None:
            continue
        holds, shown = judged
        ok = holds == literal.positive
        checks.append({"effect": str(literal), "holds": ok, "observed": shown})
        if not ok:
            failures.append(ExecutionFailure(str(step), position, str(literal), shown))
    return failures, checks


def goal_judgements(goal: Sequence[Literal], state: WorldState, sim: Simulator) -> list[dict[str, Any]]:
    """Each goal literal judged on a (physical) state: {"goal", "holds", "observed"}; literals no
    geometry can judge are listed with holds None."""
    out: list[dict[str, Any]] = []
    for literal in goal:
        judged = judge(literal, state, sim)
        if judged is None:
            out.append({"goal": str(literal), "holds": None, "observed": "not observable"})
            continue
        holds, shown = judged
        out.append({"goal": str(literal), "holds": holds == literal.positive, "observed": shown})
    return out
