"""What a command line names: a problem (a file, '-' for standard input, a built-in example) and a
domain file, read as the `vilain-tamp` commands read them, so that the commands stay a shell over
the API (issue 26)."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.symbolic.domain import Domain

__all__ = ["ProblemSource", "list_example_problems", "read_domain_argument", "read_problem_source"]


@dataclass(frozen=True)
class ProblemSource:
    """A problem's bytes as read, with the name to show in messages (the path, `<stdin>` or the
    example's file name); `text` is what the planners read. Passed to `plan` or `solve` it is
    taken as this text, whatever it holds."""

    shown: str
    data: bytes

    @property
    def text(self) -> str:
        """The bytes as UTF-8, undecodable bytes replaced (the strict reader then names them)."""
        return self.data.decode("utf-8", errors="replace")


def list_example_problems() -> list[str]:
    """Names of the built-in example problems (usable wherever a problem is asked for)."""
    from vilain_tamp.symbolic.examples import list_example_problems as listed

    return listed()


def read_problem_source(argument: str) -> ProblemSource:
    """A problem file, '-' for standard input, or a built-in example by name, read within the
    size limit; a name that is none of these is one `InputError` line listing the examples."""
    from vilain_tamp.symbolic.examples import example_problem_path
    from vilain_tamp.symbolic.guard import MAX_PROBLEM_BYTES, read_limited

    if argument == "-":
        return ProblemSource("<stdin>", sys.stdin.buffer.read(MAX_PROBLEM_BYTES + 1))
    path = Path(argument)
    if path.exists():
        return ProblemSource(argument, read_limited(path))
    if "/" not in argument and "\\" not in argument:
        try:
            example = example_problem_path(argument)
        except InputError:
            raise InputError(
                f"no such file or built-in example problem: '{argument}' "
                f"(built-in: {', '.join(list_example_problems())})"
            ) from None
        return ProblemSource(example.name, read_limited(example))
    raise InputError("no such file", where=argument)


def read_domain_argument(argument: str | None) -> Domain:
    """The `--domain` file (checked first, so that a missing one is one line), or the packaged
    cooking domain when None."""
    from vilain_tamp.symbolic.domain import load_domain

    if argument is not None and not Path(argument).is_file():
        what = "is a directory, not a domain file" if Path(argument).is_dir() else "no such file"
        raise InputError(f"--domain: {argument}: {what}")
    return load_domain(argument)
