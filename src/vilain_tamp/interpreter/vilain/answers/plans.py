"""Reading a plan from a model's answer (the baseline, VLM-as-a-planner): steps of this domain.

Each step must name an action of the domain with the right number of declared objects of
fitting types; every bad step is named in one `AnswerError`, with the closest valid name.
"""

from __future__ import annotations

import json
from typing import Any, Mapping

from vilain_tamp.interpreter.vilain.answers.text import AnswerError, parse_json
from vilain_tamp.symbolic import names
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.issues import shorten
from vilain_tamp.symbolic.plans import PlanStep

MAX_PLAN_STEPS = 200

PLAN_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {"plan": {"type": "array", "items": {"type": "string"}}},
    "required": ["plan"],
    "additionalProperties": False,
}

PLAN_FORM = '{"plan": ["(pick b_bot cucumber tray)", "(place b_bot cucumber cutting_board)", ...]}'


def _step_tokens(entry: Any) -> list[str] | str:
    """The tokens of one plan entry, or a sentence saying why it is not a step."""
    if isinstance(entry, str):
        stripped = entry.strip()
        if not (stripped.startswith("(") and stripped.endswith(")")) or stripped.count("(") != 1 or stripped.count(")") != 1:
            return "must be one action in parentheses, like \"(pick b_bot cucumber tray)\""
        tokens = stripped[1:-1].split()
    elif isinstance(entry, dict):
        if set(entry) != {"action", "args"}:
            return f"must have exactly the keys \"action\" and \"args\", it has {sorted(entry)}"
        action, args = entry["action"], entry["args"]
        if not isinstance(action, str) or not isinstance(args, list) or not all(isinstance(a, str) for a in args):
            return "needs \"action\" as a string and \"args\" as a list of strings"
        tokens = [action.strip(), *(a.strip() for a in args)]
    else:
        return "must be a string like \"(pick b_bot cucumber tray)\""
    if not tokens or not tokens[0]:
        return "has no action name"
    bad = next((token for token in tokens if not names.is_name(token)), None)
    if bad is not None:
        return f"contains '{shorten(bad, 30)}', which is not an action or object name"
    return tokens


def check_step(tokens: list[str], domain: Domain, objects: Mapping[str, str]) -> tuple[PlanStep | None, list[str]]:
    """A step with canonical names, or the reasons it does not fit the domain and the objects."""
    schema = domain.action(tokens[0])
    if schema is None:
        suggestion = names.closest(tokens[0], domain.actions)
        hint = f" (did you mean '{suggestion}'?)" if suggestion else f"; the actions are {', '.join(domain.actions)}"
        return None, [f"'{tokens[0]}' is not an action of domain {domain.name}{hint}"]
    args = tokens[1:]
    if len(args) != len(schema.params):
        return None, [f"{schema.name} takes {len(schema.params)} arguments {schema.signature()}, got {len(args)}"]
    index = names.index(objects)
    resolved: list[str] = []
    problems: list[str] = []
    for param, arg in zip(schema.params, args):
        canonical = names.lookup(index, arg)
        if canonical is None:
            suggestion = names.closest(arg, objects)
            hint = f" (did you mean '{suggestion}'?)" if suggestion else ""
            problems.append(f"'{arg}' is not one of the objects{hint}")
            continue
        kind = objects[canonical]
        if not domain.is_subtype(kind, param.type):
            fitting = [name for name, other in objects.items() if domain.is_subtype(other, param.type)]
            problems.append(
                f"'{canonical}' is a {kind}, but {param.name} of {schema.name} must be a {param.type}"
                + (f" ({', '.join(fitting)})" if fitting else "")
            )
            continue
        resolved.append(canonical)
    if problems:
        return None, problems
    return PlanStep(schema.name, tuple(resolved)), []


def parse_plan(text: str, domain: Domain, objects: Mapping[str, str]) -> list[PlanStep]:
    """Steps from `{"plan": [...]}` (or a bare list), each a "(action args...)" string or {action, args}."""
    data = parse_json(text)
    if isinstance(data, dict):
        if set(data) != {"plan"}:
            raise AnswerError(f"expected a JSON object with the single key \"plan\", like {PLAN_FORM}; got keys {sorted(data)}")
        data = data["plan"]
    if not isinstance(data, list):
        raise AnswerError(f"expected a list of actions, like {PLAN_FORM}")
    if not data:
        raise AnswerError("the plan is empty; list the actions that achieve the instruction")
    if len(data) > MAX_PLAN_STEPS:
        raise AnswerError(f"the plan has {len(data)} steps; tasks of this domain need a few dozen at most")
    steps: list[PlanStep] = []
    problems: list[str] = []
    for number, entry in enumerate(data, start=1):
        tokens = _step_tokens(entry)
        shown = shorten(entry if isinstance(entry, str) else json.dumps(entry), 60)
        if isinstance(tokens, str):
            problems.append(f"step {number} `{shown}` {tokens}")
            continue
        step, reasons = check_step(tokens, domain, objects)
        if step is None:
            problems.extend(f"step {number} `{shown}`: {reason}" for reason in reasons)
        else:
            steps.append(step)
    if problems:
        raise AnswerError("the plan does not fit the domain and the objects:\n" + "\n".join(f"- {p}" for p in problems))
    return steps
