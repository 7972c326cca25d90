"""Argument types and messages shared by every subcommand: checks at the door, in one line.

Each type is an argparse `type=` callable that returns the value or raises
`argparse.ArgumentTypeError("expected ..., got VALUE")`; the parser (see `cli/__init__.py`)
prints that as `vilain-tamp COMMAND: error: --flag: expected ..., got VALUE` and exits 2. So a
bad seed, budget, count, port or path never reaches numpy, OMPL, Fast Downward or the file
system, and every refusal reads the same. Values are shown shortened (`shown`) and messages are
flattened to one line (`one_line`), whatever the user typed.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from pathlib import Path
from typing import Callable, Iterable, NoReturn, Sequence

from vilain_tamp.errors import InputError

MAX_SEED = 2**32 - 1  # numpy's and OMPL's seeds are 32-bit
MAX_SECONDS = 86_400.0  # a day: any budget beyond is a typo, and larger values overflow timers
MAX_ROUNDS = 100  # N_CP,max and in-context examples
MAX_SHOWN = 200  # a value up to this long is quoted whole in a message (a long path, say)
CUT_TO = 60  # a longer one is cut to this many characters and its length is given
MAX_MESSAGE = 500
_NAME_MAX, _PATH_MAX = 255, 4095  # bytes (Linux)
_PLAIN = re.compile(r"[\w.+\-:/,=@%~]+")


def shown(value: object, limit: int = MAX_SHOWN) -> str:
    """A value as a message quotes it: bare when short and plain, else quoted, escaped and cut."""
    text = str(value)
    if text and len(text) <= limit and _PLAIN.fullmatch(text):
        return text
    if len(text) <= limit:
        return repr(text)
    return f"{text[:CUT_TO]!r}… ({len(text):,} characters)".replace("'…", "…'")


def one_line(message: str, values: Iterable[str] = ()) -> str:
    """`message` on one line and of bounded length, with long or multi-line `values` shortened."""
    for value in sorted({v for v in values if isinstance(v, str)}, key=len, reverse=True):
        if len(value) > MAX_SHOWN or not value.isprintable():
            short = shown(value)
            message = message.replace(repr(value), short).replace(value, short)
    message = re.sub(r"'([^'\n]{%d,})'" % (MAX_SHOWN + 1), lambda m: shown(m.group(1)), message)
    message = " ".join(message.split())
    if len(message) > MAX_MESSAGE:
        message = message[: MAX_MESSAGE - 120] + " … " + message[-117:]
    return message


#: the API arguments (InputError.argument) whose flag is not `--` and the name with hyphens
FLAGS = {"number": "--problem", "interpreters": "--interpreter", "motion_time_s": "--motion-time"}


def flagged(error: InputError) -> str:
    """An input error as the command says it: the API argument it is about named by its flag."""
    if not error.argument:
        return str(error)
    return f"{FLAGS.get(error.argument, '--' + error.argument.replace('_', '-'))}: {error.message}"


def _fail(expected: str, text: str) -> argparse.ArgumentTypeError:
    return argparse.ArgumentTypeError(f"expected {expected}, got {shown(text)}")


def _integer(text: str) -> int | None:
    stripped = text.strip()
    if re.fullmatch(r"[+-]?\d{1,30}", stripped):
        return int(stripped)
    return None


def count(minimum: int = 0, maximum: int | None = None) -> Callable[[str], int]:
    """A whole number in [minimum, maximum]."""

    def parse(text: str) -> int:
        value = _integer(text)
        if value is None or value < minimum:
            raise _fail("a non-negative integer" if minimum == 0 else f"a whole number of at least {minimum}", text)
        if maximum is not None and value > maximum:
            raise _fail(f"a whole number from {minimum} to {maximum}", text)
        return value

    return parse


def seed(text: str) -> int:
    """A seed of the motion planner: 0 to 2^32 - 1."""
    value = _integer(text)
    if value is None or value < 0:
        raise _fail("a non-negative integer", text)
    if value > MAX_SEED:
        raise _fail(f"a non-negative integer of at most {MAX_SEED}", text)
    return value


def number_in(low: float, high: float, expected: str, *, above: bool = False) -> Callable[[str], float]:
    """A finite number from `low` (or, with `above`, just above it) to `high`; `expected` says so."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan  # fails both comparisons
        if not ((low < value) if above else (low <= value)) or not value <= high:
            raise _fail(expected, text)
        return value

    return parse


#: A time budget: a positive, finite number of seconds, at most a day.
seconds = number_in(0.0, MAX_SECONDS, f"a positive number of seconds (at most {MAX_SECONDS:.0f})", above=True)


def positive(maximum: float) -> Callable[[str], float]:
    """A positive, finite number up to `maximum` (a rate, say)."""
    return number_in(0.0, maximum, f"a positive number (at most {maximum:g})", above=True)


def counts(minimum: int = 0, maximum: int | None = None) -> Callable[[str], tuple[int, ...]]:
    """A comma-separated list of whole numbers, e.g. "0,1,3" (sorted, without repeats)."""
    one = count(minimum, maximum)

    def parse(text: str) -> tuple[int, ...]:
        items = [item.strip() for item in text.split(",") if item.strip()]
        if not items or any(_integer(item) is None or item.lstrip("+").startswith("-") for item in items):
            raise _fail("comma-separated whole numbers such as 0,1,3", text)
        return tuple(sorted({one(item) for item in items}))

    return parse


def add_motion_budget(parser: argparse.ArgumentParser | argparse._ArgumentGroup, what: str = "each motion search",
                      queries: int | None = None, limit_s: float | None = None,
                      time_flag: str = "--motion-time") -> None:
    """--motion-queries, the counted budget that decides a motion search, and `time_flag`, only its
    outer wall-clock safety limit (default: the API's default motion budget)."""
    from vilain_tamp.api.budgets import default_motion_budget

    queries = default_motion_budget().queries if queries is None else queries
    limit_s = default_motion_budget().wall_clock_s if limit_s is None else limit_s
    parser.add_argument("--motion-queries", type=count(1), default=queries, metavar="N",
                        help=f"collision queries {what} may make (default {queries}): the counted budget "
                        "that decides it, so the answer is the same on a quiet or a loaded machine")
    parser.add_argument(time_flag, type=seconds, default=limit_s, metavar="S",
                        help=f"wall-clock safety limit of {what} (s, default {limit_s:g}); reaching it "
                        "stops the search with stop reason wall_clock_limit")


def port(text: str) -> int:
    """A TCP port, 1 to 65535."""
    value = _integer(text)
    if value is None or not 1 <= value <= 65535:
        raise _fail("a port number from 1 to 65535", text)
    return value


def path_text(text: str) -> str:
    """A string usable as a path: not empty, no NUL, not longer than the system allows."""
    if not text:
        raise _fail("a path", text)
    if "\x00" in text:
        raise argparse.ArgumentTypeError("a path cannot contain a NUL character")
    encoded = os.fsencode(text)
    if len(encoded) > _PATH_MAX:
        raise argparse.ArgumentTypeError(f"the path {shown(text)} is longer than {_PATH_MAX} bytes")
    for part in encoded.split(b"/"):
        if len(part) > _NAME_MAX:
            raise argparse.ArgumentTypeError(
                f"the name {shown(os.fsdecode(part))} in the path is longer than {_NAME_MAX} bytes")
    return text


def problem_source(text: str) -> str:
    """A problem argument: '-' (standard input), a file, or a built-in example's name."""
    return text if text == "-" else path_text(text)


def input_file(text: str) -> str:
    """An existing, readable file."""
    path = Path(path_text(text))
    try:
        if not path.exists():
            raise argparse.ArgumentTypeError(f"{shown(text)}: no such file")
        if path.is_dir():
            raise argparse.ArgumentTypeError(f"{shown(text)}: is a directory, not a file")
    except OSError as error:
        raise argparse.ArgumentTypeError(f"{shown(text)}: {error.strerror or error}") from None
    return text


def _nearest_existing(path: Path) -> Path:
    probe = path.absolute()
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    return probe


def output_dir(text: str) -> str:
    """A directory to write into: existing, or creatable where it would go."""
    path = Path(path_text(text))
    try:
        if path.exists() and not path.is_dir():
            raise argparse.ArgumentTypeError(f"{shown(text)} is a file, not a directory")
        parent = _nearest_existing(path)
        if not parent.is_dir():
            raise argparse.ArgumentTypeError(f"{shown(str(parent))} is not a directory")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise argparse.ArgumentTypeError(f"{shown(str(parent))} is not writable")
    except OSError as error:
        raise argparse.ArgumentTypeError(f"{shown(text)}: {error.strerror or error}") from None
    return text


def output_file(text: str) -> str:
    """A file to write: not a directory, in a directory that exists."""
    path = Path(path_text(text))
    try:
        if path.is_dir() or text.endswith("/"):
            raise argparse.ArgumentTypeError(f"{shown(text)} is a directory, not a file name")
        folder = path.parent
        if not folder.is_dir():
            raise argparse.ArgumentTypeError(f"{shown(text)}: the folder {shown(str(folder))} does not exist")
    except OSError as error:
        raise argparse.ArgumentTypeError(f"{shown(text)}: {error.strerror or error}") from None
    return text


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports every usage error as one line (no usage dump) and exit code 2.

    A value that starts with '-' right after an option that takes one (`--instruction -x`,
    `--seed -1`) is taken as that option's value unless it is an option of the command or looks
    like one (`--word`); then the error says to write `--option=VALUE`.
    """

    top_level = False

    def parse_known_args(self, args: Sequence[str] | None = None,  # type: ignore[override]  # typeshed overloads it per namespace type
                         namespace: argparse.Namespace | None = None) -> tuple[argparse.Namespace, list[str]]:
        given = list(sys.argv[1:] if args is None else args)
        self._given = given
        namespace, extras = super().parse_known_args(_join_dash_values(self, given), namespace)
        if extras and not self.top_level:  # say it with this command's name, not the top level's
            self.error("unrecognized arguments: " + " ".join(extras))
        return namespace, extras

    def error(self, message: str) -> NoReturn:
        message = re.sub(r"^argument ", "", message)
        needs_value = re.fullmatch(r"(\S+): expected one argument", message)
        if needs_value:
            flag = needs_value.group(1).split("/")[-1]
            given = list(getattr(self, "_given", ()))
            after = [given[i + 1] for i, token in enumerate(given[:-1])
                     if flag in getattr(_value_action(self, token), "option_strings", ())]
            message = f"{flag}: expected a value"
            if any(token.startswith("-") for token in after):
                message += f"; to pass one that starts with '-', write {flag}=VALUE"
        elif message.startswith("the following arguments are required"):
            dashed = [t for t in getattr(self, "_given", ()) if t.startswith("-") and len(t) > 1
                      and t.split("=", 1)[0] not in self._option_string_actions]
            if dashed:
                message += f"; an argument that starts with '-' goes after '--': {self.prog} -- {dashed[0]}"
        print(f"{self.prog}: error: {one_line(message, getattr(self, '_given', ()))}", file=sys.stderr)
        raise SystemExit(2)


def _value_action(parser: argparse.ArgumentParser, token: str) -> argparse.Action | None:
    """The option action `token` names (exactly or as an abbreviation) when it takes one value."""
    actions = parser._option_string_actions
    action = actions.get(token)
    if action is None and token.startswith("--") and "=" not in token and parser.allow_abbrev:
        matches = {actions[o] for o in actions if o.startswith(token) and o.startswith("--")}
        action = matches.pop() if len(matches) == 1 else None
    if action is None or action.nargs is not None or not action.option_strings:
        return None
    return action


def _looks_like_option(parser: argparse.ArgumentParser, token: str) -> bool:
    return token in parser._option_string_actions or bool(re.match(r"--[A-Za-z]", token))


def _join_dash_values(parser: argparse.ArgumentParser, args: list[str]) -> list[str]:
    out: list[str] = []
    i = 0
    while i < len(args):
        token = args[i]
        if token == "--":
            out.extend(args[i:])
            break
        if i + 1 < len(args) and _value_action(parser, token) is not None:
            value = args[i + 1]
            if value.startswith("-") and value not in ("-", "--") and not _looks_like_option(parser, value):
                out.append(f"{token}={value}")
                i += 2
                continue
        out.append(token)
        i += 1
    return out
