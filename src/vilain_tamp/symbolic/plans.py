"""Plans: action steps, reading plan text, and executing plans symbolically.

A plan comes from Fast Downward or, in the baseline, straight from a model, so `parse_plan_text`
is as strict and as explanatory as the problem reader. `simulate` runs a plan over a problem's
STRIPS semantics (the motion layer reads the facts that hold before each step from it), and
`validate_plan` says whether a plan works: the first step that cannot be applied with its unmet
preconditions, and which goal literals do not hold at the end.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any, Sequence

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import issues as kinds, names
from vilain_tamp.symbolic.domain import ActionSchema, Domain
from vilain_tamp.symbolic.guard import check_text
from vilain_tamp.symbolic.issues import shorten
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.value import Problem


@dataclass(frozen=True)
class PlanStep:
    """One ground action, e.g. `(pick b_bot cucumber tray)`."""

    action: str
    args: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.args, tuple):
            object.__setattr__(self, "args", tuple(self.args))

    def __str__(self) -> str:
        return "(" + " ".join((self.action, *self.args)) + ")"


@dataclass(frozen=True)
class ParsedPlan:
    """Steps read from plan text; `issues` lists lines that could not be read or resolved."""

    steps: list[PlanStep]
    issues: list[Issue] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.issues


MAX_PLAN_ISSUES = 50
MAX_SUGGESTION_CANDIDATES = 2000
_NUMBERING = re.compile(r"(?:step\s*)?\d+\s*[.):]\s*", re.IGNORECASE)


def parse_plan_text(text: str | bytes, domain: Domain | None = None, problem: Problem | None = None) -> ParsedPlan:
    """Read one action per line: `(pick b_bot cucumber tray)`, optionally numbered (`1.`, `2)`).

    Lines that are empty or start with `;` (Fast Downward's `; cost = 7`) are skipped. With a
    domain (and a problem), names are resolved to their canonical spelling and unknown names
    become issues with suggestions; Fast Downward prints names in lower case.
    """
    guarded = check_text(text, what="plan text")
    if guarded.text is None:
        return ParsedPlan([], guarded.issues)
    steps: list[PlanStep] = []
    issues: list[Issue] = []
    known = [*problem.objects, *domain.constants] if problem is not None and domain is not None else []
    if len(known) > MAX_SUGGESTION_CANDIDATES:
        known = []  # too many to search for suggestions; names are still resolved exactly
    for number, raw in enumerate(guarded.text.splitlines(), start=1):
        if len(issues) >= MAX_PLAN_ISSUES:
            issues.append(Issue(kinds.TOO_MANY_ISSUES, f"stopped after {MAX_PLAN_ISSUES} issues", number))
            break
        line = raw.split(";", 1)[0]
        stripped = line.strip()
        if not stripped:
            continue
        column = len(line) - len(line.lstrip()) + 1
        numbering = _NUMBERING.match(stripped)
        if numbering and stripped[numbering.end() :].strip():
            column += numbering.end()
            stripped = stripped[numbering.end() :].strip()
        if stripped.startswith("("):
            if not stripped.endswith(")") or stripped.count("(") != 1 or stripped.count(")") != 1:
                issues.append(
                    Issue(
                        kinds.SYNTAX,
                        "expected one action per line, like (pick b_bot cucumber tray)",
                        number,
                        column,
                        shorten(stripped),
                    )
                )
                continue
            tokens = stripped[1:-1].split()
        else:
            tokens = stripped.split()
        if not tokens or not all(names.is_name(token) for token in tokens):
            bad = next((token for token in tokens if not names.is_name(token)), stripped)
            issues.append(
                Issue(
                    kinds.SYNTAX if not tokens else kinds.INVALID_NAME,
                    f"'{shorten(bad, 40)}' is not an action or object name; expected a line like "
                    "(pick b_bot cucumber tray)",
                    number,
                    column,
                    shorten(stripped),
                )
            )
            continue
        step, problems = _resolve(PlanStep(tokens[0], tuple(tokens[1:])), domain, problem, known)
        issues.extend(
            Issue(kind, message, number, column, shorten(stripped), suggestion)
            for kind, message, suggestion in problems
        )
        steps.append(step)
    return ParsedPlan(steps, issues)


def _resolve(
    step: PlanStep, domain: Domain | None, problem: Problem | None, known: list[str]
) -> tuple[PlanStep, list[tuple[str, str, str | None]]]:
    """Canonical names for a step, plus (kind, message, suggestion) for what cannot be resolved."""
    if domain is None:
        return step, []
    found: list[tuple[str, str, str | None]] = []
    action = domain.action_name(step.action)
    if action is None:
        found.append(
            (
                kinds.UNKNOWN_ACTION,
                f"'{step.action}' is not an action of domain {domain.name}",
                names.closest(step.action, domain.actions),
            )
        )
        return step, found
    schema = domain.actions[action]
    if len(step.args) != len(schema.params):
        found.append(
            (kinds.WRONG_ARITY, f"{action} takes {len(schema.params)} arguments {schema.signature()}, got {len(step.args)}", None)
        )
    args = list(step.args)
    if problem is not None:
        for position, arg in enumerate(step.args):
            canonical = problem.object_name(arg) or domain.constant_name(arg)
            if canonical is None:
                found.append(
                    (kinds.UNKNOWN_OBJECT, f"'{arg}' is not an object of the problem", names.closest(arg, known))
                )
            else:
                args[position] = canonical
    return PlanStep(action, tuple(args)), found


# -- execution ------------------------------------------------------------------------------


@dataclass(frozen=True)
class StepCheck:
    """Whether one step can be applied in a state, and if not, why."""

    failure: str | None  # None, or an issue kind: unknown_action, wrong_arity, unknown_object, ...
    message: str = ""
    unmet: tuple[Literal, ...] = ()
    schema: ActionSchema | None = None
    binding: dict[str, str] | None = None


def _object_type(domain: Domain, problem: Problem, name: str) -> tuple[str, str] | None:
    """(canonical name, type) of an object or constant, looked up case-insensitively."""
    canonical = problem.object_name(name)
    if canonical is not None:
        return canonical, problem.objects[canonical]
    constant = domain.constant_name(name)
    if constant is not None:
        return constant, domain.constants[constant]
    return None


def check_step(domain: Domain, problem: Problem, state: frozenset[Atom], step: PlanStep) -> StepCheck:
    """Ground `step` against the domain and problem and test its preconditions in `state`."""
    schema = domain.action(step.action)
    if schema is None:
        suggestion = names.closest(step.action, domain.actions)
        hint = f" (did you mean '{suggestion}'?)" if suggestion else ""
        return StepCheck(kinds.UNKNOWN_ACTION, f"'{step.action}' is not an action of domain {domain.name}{hint}")
    if len(step.args) != len(schema.params):
        return StepCheck(
            kinds.WRONG_ARITY,
            f"{schema.name} takes {len(schema.params)} arguments {schema.signature()}, got {len(step.args)}",
        )
    args: list[str] = []
    for param, arg in zip(schema.params, step.args):
        found = _object_type(domain, problem, arg)
        if found is None:
            return StepCheck(kinds.UNKNOWN_OBJECT, f"'{arg}' is not an object of problem {problem.name}")
        canonical, kind = found
        if not domain.is_subtype(kind, param.type):
            return StepCheck(
                kinds.TYPE_MISMATCH,
                f"'{canonical}' is a {kind}, but {param.name} of {schema.name} must be a {param.type}",
            )
        args.append(canonical)
    binding = schema.bind(tuple(args))
    unmet = tuple(
        ground for ground in (literal.substitute(binding) for literal in schema.preconditions) if not ground.holds_in(state)
    )
    if unmet:
        return StepCheck(
            "unmet_preconditions",
            "unmet preconditions: " + " ".join(str(literal) for literal in unmet),
            unmet,
            schema,
            binding,
        )
    return StepCheck(None, "", (), schema, binding)


def apply_step(state: frozenset[Atom], check: StepCheck) -> frozenset[Atom]:
    """The successor state (PDDL semantics: deletes first, then adds, so an add wins)."""
    assert check.schema is not None and check.binding is not None
    deleted = {atom.substitute(check.binding) for atom in check.schema.delete_effects}
    added = {atom.substitute(check.binding) for atom in check.schema.add_effects}
    return frozenset((state - deleted) | added)


def simulate(domain: Domain, problem: Problem, steps: Sequence[PlanStep]) -> list[frozenset[Atom]]:
    """States along a plan: `states[i]` holds before step i, `states[-1]` after the last applied step.

    Stops at the first step that cannot be applied, so `len(states) == len(steps) + 1` exactly
    when every step applies; `validate_plan` says why one did not.
    """
    states = [problem.init]
    for step in steps:
        check = check_step(domain, problem, states[-1], step)
        if check.failure is not None:
            break
        states.append(apply_step(states[-1], check))
    return states


@dataclass(frozen=True)
class PlanValidation:
    """Does a plan solve a problem? If not: the first failing step and what it lacked."""

    valid: bool
    failed_step: int | None  # 0-based index of the first step that cannot be applied
    unmet: list[Literal]  # that step's unmet preconditions, ground
    goal_reached: bool  # the goal holds after the last applied step
    unmet_goals: list[Literal]  # goal literals that do not hold there
    failure: str | None = None  # unknown_action, wrong_arity, unknown_object, type_mismatch, unmet_preconditions
    message: str = ""
    failed_action: PlanStep | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "valid": self.valid,
            "failed_step": self.failed_step,
            "failed_action": str(self.failed_action) if self.failed_action else None,
            "failure": self.failure,
            "unmet": [str(literal) for literal in self.unmet],
            "goal_reached": self.goal_reached,
            "unmet_goals": [str(literal) for literal in self.unmet_goals],
            "message": self.message,
        }


def validate_plan(domain: Domain, problem: Problem, steps: Sequence[PlanStep]) -> PlanValidation:
    """Execute a plan symbolically and report the first failure, or whether the goal is reached."""
    state = problem.init
    for index, step in enumerate(steps):
        check = check_step(domain, problem, state, step)
        if check.failure is not None:
            unmet_goals = [literal for literal in problem.goal if not literal.holds_in(state)]
            return PlanValidation(
                valid=False,
                failed_step=index,
                unmet=list(check.unmet),
                goal_reached=False,
                unmet_goals=unmet_goals,
                failure=check.failure,
                message=f"step {index + 1} {step} cannot be applied: {check.message}",
                failed_action=step,
            )
        state = apply_step(state, check)
    unmet_goals = [literal for literal in problem.goal if not literal.holds_in(state)]
    if unmet_goals:
        verb = "does" if len(unmet_goals) == 1 else "do"
        message = (
            "every step applies, but the goal is not reached: "
            + " ".join(str(literal) for literal in unmet_goals)
            + f" {verb} not hold at the end"
        )
        return PlanValidation(False, None, [], False, unmet_goals, "goal_not_reached", message)
    return PlanValidation(True, None, [], True, [], None, f"the plan of {len(steps)} steps reaches the goal")
