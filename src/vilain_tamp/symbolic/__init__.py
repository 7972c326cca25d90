"""The symbolic layer: the PDDL domain and its knowledge, problems, validation, Fast Downward,
plan execution and problem comparison. It knows nothing about geometry or models.

Typical use::

    domain = load_domain()                      # the built-in cooking domain
    report = validate_problem(text, domain)     # never raises; issues with line/column
    result = plan(domain, report.problem)       # Fast Downward; status, steps, exit meaning
    check = validate_plan(domain, report.problem, result.steps)
"""

from vilain_tamp.symbolic.compare import ProblemComparison, SetScore, compare_problems
from vilain_tamp.symbolic.domain import ActionSchema, Domain, TypedParam, builtin_domain_path, load_domain
from vilain_tamp.symbolic.examples import example_problem_path, list_example_problems, load_example_problem
from vilain_tamp.symbolic.issues import Issue
from vilain_tamp.symbolic.knowledge import DomainKnowledge, ObjectCharacteristic, load_knowledge
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.planner import DEFAULT_SEARCH, PlannerResult, plan
from vilain_tamp.symbolic.plans import PlanStep, PlanValidation, parse_plan_text, simulate, validate_plan
from vilain_tamp.symbolic.problem import ParsedProblem, Problem, parse_problem, write_problem
from vilain_tamp.symbolic.validate import ValidationReport, validate_problem

__all__ = [
    "ActionSchema",
    "Atom",
    "DEFAULT_SEARCH",
    "Domain",
    "DomainKnowledge",
    "Issue",
    "Literal",
    "ObjectCharacteristic",
    "ParsedProblem",
    "PlanStep",
    "PlanValidation",
    "PlannerResult",
    "Problem",
    "ProblemComparison",
    "SetScore",
    "TypedParam",
    "ValidationReport",
    "builtin_domain_path",
    "compare_problems",
    "example_problem_path",
    "list_example_problems",
    "load_domain",
    "load_example_problem",
    "load_knowledge",
    "parse_plan_text",
    "parse_problem",
    "plan",
    "simulate",
    "validate_plan",
    "validate_problem",
    "write_problem",
]
