"""In-context examples: (instruction, problem) pairs of other problems of the same task.

ViLaIn-TAMP replaces examples with descriptions by default; the ablation adds N examples (paper
V-C). The pairs are parsed once, against the domain, so a broken example is a configuration
error at construction rather than a confusing prompt. Each estimator is shown the part of an
example that matches its own input and output: the initial-state estimator the objects and the
initial state, the goal estimator the instruction, objects, initial state and goal.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from vilain_tamp.errors import InputError
from vilain_tamp.interpreter.vilain.answers.pddl import goal_text, init_text
from vilain_tamp.interpreter.vilain.estimators.prompting import describe_objects, render
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem


@dataclass(frozen=True)
class Example:
    instruction: str
    problem: Problem


def parse_examples(pairs: Sequence[tuple[str, str]], domain: Domain) -> tuple[Example, ...]:
    """In-context examples from (instruction, problem text) pairs, each problem validated against the domain."""
    examples = []
    for number, pair in enumerate(pairs, start=1):
        if not (isinstance(pair, (tuple, list)) and len(pair) == 2 and all(isinstance(p, str) for p in pair)):
            raise InputError(f"in-context example {number} must be an (instruction, problem_text) pair of strings")
        instruction, text = pair
        parsed = parse_problem(text, domain)
        if parsed.problem is None:
            first = parsed.issues[0].render() if parsed.issues else "unknown issue"
            raise InputError(f"in-context example {number} is not a valid problem: {first}")
        examples.append(Example(instruction.strip(), parsed.problem))
    return tuple(examples)


def init_examples(examples: Sequence[Example]) -> str:
    """The examples block of the initial-state prompt ('' without examples)."""
    if not examples:
        return ""
    shown = [
        render(
            "example_initial_state",
            number=str(number),
            objects=describe_objects(example.problem.objects),
            init=init_text(example.problem.init),
        )
        for number, example in enumerate(examples, start=1)
    ]
    return render("examples_block", examples="\n".join(shown))


def goal_examples(examples: Sequence[Example]) -> str:
    """The examples block of the goal prompt ('' without examples)."""
    if not examples:
        return ""
    shown = [
        render(
            "example_goal",
            number=str(number),
            instruction=example.instruction,
            objects=describe_objects(example.problem.objects),
            init=init_text(example.problem.init),
            goal=goal_text(example.problem.goal),
        )
        for number, example in enumerate(examples, start=1)
    ]
    return render("examples_block", examples="\n".join(shown))
