"""The symbolic layer: the PDDL domain and its knowledge, problems, validation, Fast Downward,
plan execution and problem comparison. It knows nothing about geometry or models.

Typical use::

    domain = load_domain()                      # the built-in cooking domain
    report = validate_problem(text, domain)     # never raises; issues with line/column
    result = plan(domain, report.problem)       # Fast Downward; status, steps, exit meaning
    check = validate_plan(domain, report.problem, result.steps)
"""

from vilain_tamp import _lazy_exports

#: public name -> the module defining it; loaded on first use (`import vilain_tamp.symbolic` stays cheap)
_EXPORTS = {
    "ProblemComparison": ".compare",
    "SetScore": ".compare",
    "compare_problems": ".compare",
    "ActionSchema": ".domain",
    "Domain": ".domain",
    "TypedParam": ".domain",
    "builtin_domain_path": ".domain",
    "load_domain": ".domain",
    "example_problem_path": ".examples",
    "list_example_problems": ".examples",
    "load_example_problem": ".examples",
    "Issue": ".issues",
    "DomainKnowledge": ".knowledge",
    "ObjectCharacteristic": ".knowledge",
    "load_knowledge": ".knowledge",
    "Atom": ".logic",
    "Literal": ".logic",
    "DEFAULT_SEARCH": ".planner",
    "PlannerResult": ".planner_result",
    "plan": ".planner",
    "PlanStep": ".plans",
    "PlanValidation": ".plans",
    "parse_plan_text": ".plans",
    "simulate": ".plans",
    "validate_plan": ".plans",
    "ParsedProblem": ".problem",
    "Problem": ".problem",
    "parse_problem": ".problem",
    "write_problem": ".problem",
    "ValidationReport": ".validate",
    "validate_problem": ".validate",
}

__all__ = sorted(_EXPORTS)

__getattr__, __dir__ = _lazy_exports(__name__, _EXPORTS)

