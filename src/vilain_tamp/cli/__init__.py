"""The `vilain-tamp` command.

Each subcommand lives in its own module of this package and exposes
`register(subparsers)`, which adds its parser and sets `func` to a callable taking the parsed
arguments and returning the exit code. Bad input surfaces as `InputError` and becomes one line
on stderr with exit code 2 (usage) or the code the command chose.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from typing import Sequence

from vilain_tamp import __version__
from vilain_tamp.errors import InputError
from vilain_tamp.world.gl import RenderingUnavailable

# Modules under vilain_tamp.cli that contribute subcommands, in help order.
COMMAND_MODULES = [
    "symbolic_commands",
    "render_command",
    "tamp_command",
    "dataset_command",
    "episode_commands",
    "eval_command",
]


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors as one line and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="vilain-tamp", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"vilain-tamp {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMAND_MODULES:
        module = importlib.import_module(f"vilain_tamp.cli.{name}")
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    code = _run(argv)
    if argv is None and "ompl" in sys.modules:
        # OMPL's nanobind bindings print dozens of harmless "leaked" lines at interpreter exit;
        # a console run ends here instead, after flushing, so users see only our output.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    return code


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except InputError as error:
        print(f"vilain-tamp {args.command}: error: {error}", file=sys.stderr)
        return 2
    except RenderingUnavailable as error:  # a missing system library, said in one line
        print(f"vilain-tamp {args.command}: error: {error}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
