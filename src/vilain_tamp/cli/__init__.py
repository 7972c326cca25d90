"""The `vilain-tamp` command.

Each subcommand lives in its own module of this package and exposes
`register(subparsers)`, which adds its parser and sets `func` to a callable taking the parsed
arguments and returning the exit code. Arguments are checked at the door by the types in
`cli/arguments.py`; a bad one, like any argparse error, is one line on stderr and exit code 2
(argparse leaves through `SystemExit(2)`; `--help` prints the usage as usual). Bad input found
later surfaces as `InputError` and becomes one line with exit code 2 (naming the flag when the
API's error names its argument); a file-system error on a path the user gave does too. Long or multi-line values are shortened in every message.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from typing import Sequence

from vilain_tamp import __version__
from vilain_tamp.api import RenderingUnavailable
from vilain_tamp.cli.arguments import OneLineParser, flagged, one_line
from vilain_tamp.errors import InputError

__all__ = ["COMMAND_MODULES", "build_parser", "main"]

# Modules under vilain_tamp.cli that contribute subcommands, in help order.
COMMAND_MODULES = [
    "symbolic_commands",
    "render_command",
    "tamp_command",
    "dataset_command",
    "episode_commands",
    "eval_command",
    "execute_command",
    "report_command",
    "view_command",
    "prompts_command",
]


def build_parser() -> argparse.ArgumentParser:
    """The `vilain-tamp` argument parser with every subcommand registered."""
    parser = OneLineParser(prog="vilain-tamp", description=__doc__.splitlines()[0])
    parser.top_level = True
    parser.add_argument("--version", action="version", version=f"vilain-tamp {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for name in COMMAND_MODULES:
        module = importlib.import_module(f"vilain_tamp.cli.{name}")
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the `vilain-tamp` command with `argv` (default: sys.argv) and return its exit code."""
    code = _run(argv)
    if argv is None and "ompl" in sys.modules:
        # OMPL's nanobind bindings print dozens of harmless "leaked" lines at interpreter exit;
        # a console run ends here instead, after flushing, so users see only our output.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    return code


def _run(argv: Sequence[str] | None) -> int:
    given = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(given)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2

    def fail(message: str, code: int) -> int:
        print(f"vilain-tamp {args.command}: error: {one_line(message, given)}", file=sys.stderr)
        return code

    try:
        return int(args.func(args) or 0)
    except InputError as error:  # the API's, about one of its arguments, names the flag
        return fail(flagged(error), 2)
    except RenderingUnavailable as error:  # a missing system library, said in one line
        return fail(str(error), 3)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as error:
        if error.filename is None:  # not about a path: a bug or the machine, keep the traceback
            raise
        return fail(f"cannot use {error.filename}: {error.strerror or error}", 2)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
