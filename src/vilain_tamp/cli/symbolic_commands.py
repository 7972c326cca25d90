"""`vilain-tamp validate` and `vilain-tamp plan`: the symbolic layer from the command line.

Both read a problem file (or a built-in example by name) against a domain (default: the built-in
cooking domain). Exit codes: 0 valid / solved, 1 invalid / not solved, 2 usage errors and
unreadable files. `--json` prints the same records the library returns.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from vilain_tamp.cli.arguments import count, path_text, problem_source, seconds
from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.examples import example_problem_path, list_example_problems
from vilain_tamp.symbolic.guard import MAX_PROBLEM_BYTES, read_limited
from vilain_tamp.symbolic.issues import render_issues
from vilain_tamp.symbolic.planner import (
    DEFAULT_MEMORY_LIMIT_MB,
    DEFAULT_SEARCH,
    DEFAULT_TIME_LIMIT_S,
    OPTIMAL_SEARCH,
    OPTIMAL_UP_TO_GOALS,
    SATISFICING_SEARCH,
    plan,
)
from vilain_tamp.symbolic.validate import validate_problem

PROBLEM_HELP = "a PDDL problem file, '-' for standard input, or the name of a built-in example problem ({})"


MAX_MEMORY_MB = 1 << 20  # 1 TiB


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `validate` and `plan` subcommands."""
    examples = ", ".join(list_example_problems())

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
        default=DEFAULT_TIME_LIMIT_S,
        help=f"planner CPU time limit in seconds, rounded up to whole seconds (default {DEFAULT_TIME_LIMIT_S:g})",
    )
    planner.add_argument(
        "--memory-limit",
        metavar="MB",
        type=count(64, MAX_MEMORY_MB),
        default=DEFAULT_MEMORY_LIMIT_MB,
        help=f"planner memory limit in MiB (default {DEFAULT_MEMORY_LIMIT_MB})",
    )
    planner.add_argument(
        "--search", metavar="CONFIG", default=DEFAULT_SEARCH,
        help=f"Fast Downward search (default {DEFAULT_SEARCH}: {OPTIMAL_SEARCH} up to {OPTIMAL_UP_TO_GOALS} goal "
             f"literals, else {SATISFICING_SEARCH})",
    )
    planner.add_argument("--json", action="store_true", help="print the planner result as JSON")
    planner.set_defaults(func=run_plan)


def read_problem(argument: str) -> tuple[str, bytes]:
    """(name to show, bytes) of a problem file or a built-in example."""
    if argument == "-":
        return "<stdin>", sys.stdin.buffer.read(MAX_PROBLEM_BYTES + 1)
    path = Path(argument)
    if path.exists():
        return argument, read_limited(path)
    if "/" not in argument and "\\" not in argument:
        try:
            example = example_problem_path(argument)
        except InputError:
            raise InputError(
                f"no such file or built-in example problem: '{argument}' "
                f"(built-in: {', '.join(list_example_problems())})"
            ) from None
        return example.name, read_limited(example)
    raise InputError("no such file", where=argument)


def domain_argument(argument: str | None) -> Domain:
    """The --domain file (checked here, so that a missing one is one line and exit 2), or the built-in domain."""
    if argument is not None and not Path(argument).is_file():
        what = "is a directory, not a domain file" if Path(argument).is_dir() else "no such file"
        raise InputError(f"--domain: {argument}: {what}")
    return load_domain(argument)


def _print_json(data: object) -> None:
    print(json.dumps(data, indent=2, ensure_ascii=False))


def run_validate(args: argparse.Namespace) -> int:
    domain = domain_argument(args.domain)
    shown, data = read_problem(args.problem)
    report = validate_problem(data, domain)
    if args.json:
        _print_json(report.to_dict())
    elif report.valid and report.problem is not None:
        problem = report.problem
        print(
            f"{shown}: valid problem '{problem.name}' for domain {domain.name} "
            f"({len(problem.objects)} objects, {len(problem.init)} initial facts, {len(problem.goal)} goal literals)"
        )
    else:
        print(render_issues(report.issues, shown))
        count = len(report.issues)
        print(f"{shown}: invalid ({count} issue{'s' if count != 1 else ''})")
    return 0 if report.valid else 1


def run_plan(args: argparse.Namespace) -> int:
    domain = domain_argument(args.domain)
    shown, data = read_problem(args.problem)
    result = plan(domain, data, time_limit_s=args.time_limit, memory_limit_mb=args.memory_limit, search=args.search)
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
            print(render_issues(result.issues, shown))
    return 0 if result.solved else 1
