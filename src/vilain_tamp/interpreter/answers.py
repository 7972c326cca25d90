"""Strict readers for what a model answers: boxes (JSON), PDDL sections and problems, plans (JSON).

Model output is untrusted input. Every reader here either returns a checked value or raises
`AnswerError`, whose text is written for the model: it says what was wrong and what to answer
instead, so the conversation can ask once more (see `estimators.conversation`). Nothing is ever
evaluated; JSON goes through `json.loads` plus shape checks, PDDL through the symbolic reader and
the problem validator. The only leniency is unwrapping a single Markdown code fence, because
chat models add one even when told not to and the fence carries no meaning.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from vilain_tamp.symbolic import names
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.guard import check_text
from vilain_tamp.symbolic.issues import INTERNAL_ERROR, Issue, shorten
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.symbolic.problem import Problem
from vilain_tamp.symbolic.sexpr import SList, Symbol, read, source_of
from vilain_tamp.symbolic.validate import validate_problem

MAX_ANSWER_CHARS = 200_000  # a section, problem or plan of this domain is a few kilobytes
MAX_BOXES = 100
MAX_PLAN_STEPS = 200

_FENCE = re.compile(r"^[ \t]*(`{3,}|~{3,})[ \t]*([A-Za-z0-9_+\-]*)[ \t]*$", re.MULTILINE)


class AnswerError(ValueError):
    """An answer that cannot be used; `str(error)` is the explanation shown to the model.

    `issues` holds the validator's records when the answer was PDDL; `section` is the PDDL
    the answer contained, when one could be read, for the best-effort problem text.
    """

    def __init__(self, reason: str, issues: Sequence[Issue] = (), section: str | None = None) -> None:
        self.reason = reason
        self.issues = tuple(issues)
        self.section = section
        super().__init__(reason if not issues else reason + "\n" + describe_issues(issues))


class ReaderBug(RuntimeError):
    """The validator reported an internal error: a bug of ours, never shown to a model as its mistake."""


def describe_issue(issue: Issue) -> str:
    """One issue without line and column: they point into text the model never saw as a whole."""
    hint = f" (did you mean '{issue.suggestion}'?)" if issue.suggestion else ""
    quoted = issue.text and f"'{issue.text}'" in issue.message
    where = f" in `{shorten(issue.text, 60)}`" if issue.text and not quoted else ""
    return f"- {issue.kind}: {issue.message}{where}{hint}"


def describe_issues(issues: Sequence[Issue], limit: int = 12) -> str:
    lines = [describe_issue(issue) for issue in issues[:limit]]
    if len(issues) > limit:
        lines.append(f"- ... and {len(issues) - limit} more")
    return "\n".join(lines)


# -- text --------------------------------------------------------------------------------------


def strip_fences(text: str) -> str:
    """The content of the one fenced block in `text`, or `text` itself when it has no fence.

    Prose around a single fence is dropped (it is the model talking about its answer); two or
    more fenced blocks are ambiguous and rejected.
    """
    if not isinstance(text, str):
        raise AnswerError(f"the answer is not text but {type(text).__name__}")
    if len(text) > MAX_ANSWER_CHARS:
        raise AnswerError(f"the answer is {len(text):,} characters long; a complete answer needs a few thousand")
    fences = list(_FENCE.finditer(text))
    if not fences:
        return text.strip()
    if len(fences) == 1:
        raise AnswerError("the answer opens a ``` code block and never closes it")
    if len(fences) > 2:
        raise AnswerError("the answer has several code blocks; give exactly one answer")
    opening, closing = fences
    if opening.group(1)[0] != closing.group(1)[0] or closing.group(2):
        raise AnswerError("the answer's code block is not closed by a matching ``` line")
    return text[opening.end() : closing.start()].strip()


def _guarded(text: str) -> str:
    guarded = check_text(text, MAX_ANSWER_CHARS, what="answer")
    if guarded.text is None:
        raise AnswerError("the answer cannot be read", guarded.issues)
    return guarded.text


# -- JSON --------------------------------------------------------------------------------------


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def parse_json(text: str) -> Any:
    """Strict JSON (no NaN or Infinity), fences removed; the error names the position."""
    body = _guarded(strip_fences(text))
    if not body:
        raise AnswerError("the answer is empty; expected JSON")
    try:
        return json.loads(body, parse_constant=_refuse_constant)
    except json.JSONDecodeError as error:
        start = body[:60]
        raise AnswerError(
            f"the answer is not valid JSON ({error.msg} at line {error.lineno} column {error.colno}); "
            f"it starts with {start!r}"
        ) from None
    except (ValueError, RecursionError) as error:
        raise AnswerError(f"the answer is not usable JSON ({error})") from None


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class LabelledBox:
    """A detection as the model wrote it: a label and a box normalised to 0..1 (x right, y down)."""

    label: str
    xmin: float
    ymin: float
    xmax: float
    ymax: float

    @property
    def box(self) -> tuple[float, float, float, float]:
        return (self.xmin, self.ymin, self.xmax, self.ymax)

    @property
    def area(self) -> float:
        return max(0.0, self.xmax - self.xmin) * max(0.0, self.ymax - self.ymin)

    def iou(self, other: "LabelledBox") -> float:
        """Intersection over union of the two boxes."""
        width = min(self.xmax, other.xmax) - max(self.xmin, other.xmin)
        height = min(self.ymax, other.ymax) - max(self.ymin, other.ymin)
        if width <= 0 or height <= 0:
            return 0.0
        overlap = width * height
        return overlap / (self.area + other.area - overlap)


BOXES_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {
        "objects": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "label": {"type": "string"},
                    "box": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
                },
                "required": ["label", "box"],
                "additionalProperties": False,
            },
        }
    },
    "required": ["objects"],
    "additionalProperties": False,
}

BOXES_FORM = '{"objects": [{"label": "plate", "box": [0.10, 0.42, 0.31, 0.60]}, ...]}'


def parse_boxes(text: str) -> list[LabelledBox]:
    """Boxes from `{"objects": [{"label", "box"}, ...]}` (a bare list of the same entries is accepted)."""
    data = parse_json(text)
    if isinstance(data, dict):
        extra = sorted(set(data) - {"objects"})
        if extra or "objects" not in data:
            raise AnswerError(f"expected a JSON object with the single key \"objects\", like {BOXES_FORM}; got keys {sorted(data)}")
        data = data["objects"]
    if not isinstance(data, list):
        raise AnswerError(f"expected a list of detected objects, like {BOXES_FORM}")
    if len(data) > MAX_BOXES:
        raise AnswerError(f"the answer lists {len(data)} objects; a kitchen scene holds a handful")
    boxes: list[LabelledBox] = []
    problems: list[str] = []
    for position, entry in enumerate(data, start=1):
        where = f"entry {position}"
        if not isinstance(entry, dict):
            problems.append(f"{where} is not an object with \"label\" and \"box\"")
            continue
        if set(entry) != {"label", "box"}:
            problems.append(f"{where} must have exactly the keys \"label\" and \"box\", it has {sorted(entry)}")
            continue
        label, box = entry["label"], entry["box"]
        if not isinstance(label, str) or not label.strip():
            problems.append(f"{where}: \"label\" must be a non-empty string")
            continue
        if not isinstance(box, list) or len(box) != 4 or not all(_number(v) for v in box):
            problems.append(f"{where} ({shorten(label, 30)}): \"box\" must be four numbers [xmin, ymin, xmax, ymax]")
            continue
        xmin, ymin, xmax, ymax = (float(v) for v in box)
        if not all(0.0 <= v <= 1.0 for v in (xmin, ymin, xmax, ymax)):
            problems.append(
                f"{where} ({shorten(label, 30)}): box {box} is not normalised; divide pixel coordinates by the "
                "image width and height so every value is between 0 and 1"
            )
            continue
        if not (xmin < xmax and ymin < ymax):
            problems.append(f"{where} ({shorten(label, 30)}): box {box} needs xmin < xmax and ymin < ymax")
            continue
        boxes.append(LabelledBox(label.strip(), xmin, ymin, xmax, ymax))
    if problems:
        raise AnswerError("the detected objects are not well formed:\n" + "\n".join(f"- {p}" for p in problems))
    return boxes


# -- PDDL --------------------------------------------------------------------------------------


def read_section(text: str, head: str) -> str:
    """The source of the one `(head ...)` form the answer must consist of, e.g. `(:init ...)`."""
    body = _guarded(strip_fences(text))
    example = {":init": "(:init (HandEmpty a_bot) ...)", ":goal": "(:goal (and ...))"}.get(head, f"({head} ...)")
    if not body:
        raise AnswerError(f"the answer is empty; expected {example}")
    result = read(body)
    if result.issues:
        raise AnswerError("the answer is not well-formed PDDL", result.issues)
    if result.unclosed:
        raise AnswerError(
            f"unbalanced parentheses: '{source_of(result.unclosed[-1], body)[:40]}' is never closed "
            f"({len(result.unclosed)} ')' missing)"
        )
    if result.extra_closers:
        extra = result.extra_closers[0]
        raise AnswerError(f"unbalanced parentheses: a ')' at line {extra.line} column {extra.column} closes nothing")
    forms = result.forms
    sections = [form for form in forms if isinstance(form, SList) and form.head == head]
    if len(sections) == 1 and len(forms) == 1:
        return source_of_full(sections[0], body)
    if any(isinstance(form, SList) and form.head == "define" for form in forms):
        raise AnswerError(f"answer with only the {head} section, like {example}, not a whole (define ...) problem")
    if len(sections) > 1:
        raise AnswerError(f"the answer has {len(sections)} {head} sections; merge them into one")
    stray = next((form for form in forms if form not in sections), None)
    if stray is not None and sections:
        raise AnswerError(
            f"unexpected text '{source_of(stray, body)[:40]}' outside the {head} section; answer with the section only"
        )
    found = forms[0]
    what = found.text if isinstance(found, Symbol) else source_of(found, body)[:40]
    raise AnswerError(f"expected the answer to be {example}, but it starts with '{shorten(what, 40)}'")


def source_of_full(node: SList, text: str) -> str:
    """The exact source of a closed list (no shortening: it is PDDL to keep, not to quote)."""
    return text[node.start : node.end]


def object_lines(objects: Mapping[str, str]) -> list[str]:
    """`name - type` lines for an :objects section."""
    return [f"{name} - {kind}" for name, kind in objects.items()]


def problem_text(
    name: str,
    domain_name: str,
    objects: Mapping[str, str],
    init: str,
    goal: str,
    comments: Sequence[str] = (),
) -> str:
    """A problem assembled from sections given as PDDL text (used before the sections are valid)."""
    out = [f"; {line}" for line in comments]
    out += [f"(define (problem {name})", f"  (:domain {domain_name})", "  (:objects"]
    out += [f"    {line}" for line in object_lines(objects)]
    out += ["  )", "  " + init.strip(), "  " + goal.strip(), ")"]
    return "\n".join(out) + "\n"


def init_text(atoms: Sequence[Atom] | frozenset[Atom]) -> str:
    lines = "".join(f"\n    {atom}" for atom in sorted(atoms, key=lambda atom: (atom.key(), atom)))
    return f"(:init{lines}\n  )"


def goal_text(literals: Sequence[Literal]) -> str:
    lines = "".join(f"\n    {literal}" for literal in literals)
    return f"(:goal (and{lines}\n  ))"


def placeholder_goal(objects: Mapping[str, str], domain: Domain) -> Literal | None:
    """Some well-typed fact over the objects, so an :init section can be checked in a full problem."""
    for predicate, params in domain.predicates.items():
        args: list[str] = []
        for param in params:
            fitting = next((name for name, kind in objects.items() if domain.is_subtype(kind, param.type)), None)
            if fitting is None:
                break
            args.append(fitting)
        else:
            return Literal(Atom(predicate, tuple(args)))
    return None


def _validated(text: str, domain: Domain, section: str | None, reason: str) -> Problem:
    report = validate_problem(text, domain, cross_check=False)
    if any(issue.kind == INTERNAL_ERROR for issue in report.issues):
        raise ReaderBug(describe_issues(report.issues))
    if not report.valid or report.problem is None:
        raise AnswerError(reason, report.issues, section)
    return report.problem


_NOT_FITTING = "the answer does not fit the domain and the objects:"


def check_init(text: str, objects: Mapping[str, str], domain: Domain) -> frozenset[Atom]:
    """The facts of an `(:init ...)` answer, checked against the domain and the known objects."""
    section = read_section(text, ":init")
    goal = placeholder_goal(objects, domain)
    if goal is None:
        raise ReaderBug("no fact of the domain fits the objects, so an :init section cannot be checked")
    problem = _validated(problem_text("check", domain.name, objects, section, goal_text([goal])), domain, section, _NOT_FITTING)
    return problem.init


def check_goal(text: str, objects: Mapping[str, str], init: frozenset[Atom], domain: Domain) -> Problem:
    """The problem made of the objects, the checked initial facts and the `(:goal ...)` answer."""
    section = read_section(text, ":goal")
    return _validated(problem_text("check", domain.name, objects, init_text(init), section), domain, section, _NOT_FITTING)


def parse_problem_answer(text: str, domain: Domain) -> Problem:
    """A complete `(define (problem ...))` answer, validated against the domain."""
    body = _guarded(strip_fences(text))
    if not body:
        raise AnswerError("the answer is empty; expected a complete (define (problem ...) ...) problem")
    return _validated(body, domain, body, "the answer is not a valid problem of this domain:")


# -- plans -------------------------------------------------------------------------------------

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
