"""`vilain-tamp validate` and `vilain-tamp plan`: the symbolic layer from the command line.

Both read a problem file (or a built-in example by name) against a domain (default: the built-in
cooking domain). Exit codes: 0 valid / solved, 1 invalid / not solved, 2 usage errors and
unreadable files. `--json` prints the same records the library returns.
"""

from __future__ import annotations

import argparse
import json

from vilain_tamp import api
from vilain_tamp.cli.arguments import count, path_text, problem_source, seconds

PROBLEM_HELP = "a PDDL problem file, '-' for standard input, or the name of a built-in example problem ({})"


MAX_MEMORY_MB = 1 << 20  # 1 TiB


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `validate` and `plan` subcommands."""
    examples = ", ".join(api.list_example_problems())
    defaults = api.planner_defaults()

    validate = subparsers.add_parser(
        "validate",
        help="check a PDDL problem against the domain",
        description="Check a PDDL problem against the domain and report every issue with its line and "
        "column. Exit code 0 when valid, 1 when not, 2 for usage errors and unreadable files.",
    )
    validate.add_argument("problem", metavar="PROBLEM", type=problem_source, help=PROBLEM_HELP.format(examples))
    validate.add_argument("--domain", metavar="D", type=path_text,
                          help="PDDL domain file (default: the built-in cooking domain)")
    validate.add_argument("--json", action="store_true", help="print {valid, issues} as JSON")
    validate.set_defaults(func=run_validate)

    planner = subparsers.add_parser(
        "plan",
        help="solve a PDDL problem with Fast Downward",
        description="Validate a PDDL problem and solve it with Fast Downward. Exit code 0 when a plan "
        "was found, 1 when not (invalid, unsolvable, time-out, ...), 2 for usage errors.",
    )
    planner.add_argument("problem", metavar="PROBLEM", type=problem_source, help=PROBLEM_HELP.format(examples))
    planner.add_argument("--domain", metavar="D", type=path_text,
                         help="PDDL domain file (default: the built-in cooking domain)")
    planner.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds,
        default=defaults.time_limit_s,
        help=f"planner CPU time limit in seconds, rounded up to whole seconds (default {defaults.time_limit_s:g})",
    )
    planner.add_argument(
        "--memory-limit",
        metavar="MB",
        type=count(64, MAX_MEMORY_MB),
        default=defaults.memory_limit_mb,
        help=f"planner memory limit in MiB (default {defaults.memory_limit_mb})",
    )
    planner.add_argument(
        "--search", metavar="CONFIG", default=defaults.search,
        help=f"Fast Downward search (default {defaults.search}: {defaults.optimal_search} up to "
             f"{defaults.optimal_up_to_goals} goal literals, else {defaults.satisficing_search})",
    )
    planner.add_argument("--json", action="store_true", help="print the planner result as JSON")
    planner.set_defaults(func=run_plan)


def _print_json(data: object) -> None:
    print(json.dumps(data, indent=2, ensure_ascii=False))


def run_validate(args: argparse.Namespace) -> int:
    domain = api.read_domain_argument(args.domain)
    source = api.read_problem_source(args.problem)
    shown = source.shown
    report = api.validate_problem(source, domain)
    if args.json:
        _print_json(report.to_dict())
    elif report.valid and report.problem is not None:
        problem = report.problem
        print(
            f"{shown}: valid problem '{problem.name}' for domain {domain.name} "
            f"({len(problem.objects)} objects, {len(problem.init)} initial facts, {len(problem.goal)} goal literals)"
        )
    else:
        print(api.explain_issues(report.issues, shown))
        count = len(report.issues)
        print(f"{shown}: invalid ({count} issue{'s' if count != 1 else ''})")
    return 0 if report.valid else 1


def run_plan(args: argparse.Namespace) -> int:
    domain = api.read_domain_argument(args.domain)
    source = api.read_problem_source(args.problem)
    shown = source.shown
    result = api.plan(source, domain, time_limit_s=args.time_limit, memory_limit_mb=args.memory_limit,
                      search=args.search)
    if args.json:
        _print_json(result.to_dict())
    elif result.solved:
        for step in result.steps:
            print(step)
        count = len(result.steps)
        print(f"; {shown}: solved, {count} step{'s' if count != 1 else ''} in {result.time_s:.2f} s ({result.search})")
    else:
        print(f"{shown}: {result.status}: {result.exit_meaning}")
        if result.issues:
            print(api.explain_issues(result.issues, shown))
    return 0 if result.solved else 1
