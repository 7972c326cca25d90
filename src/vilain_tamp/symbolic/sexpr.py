"""A strict s-expression reader that remembers where everything is.

PDDL is s-expressions: parentheses, names and `;` comments. This reader turns text into a tree
of `Symbol` and `SList` nodes that carry 1-based line/column positions and source offsets, so
that every later complaint can point at the exact spot. It never raises on bad text: unbalanced
parentheses and over-deep nesting become `Issue` records, and the tree is still returned (with
unclosed lists marked) so that callers can guess where a parenthesis went missing.

Only ASCII whitespace separates tokens: a no-break space or a zero-width space inside a name is
junk to report, not a separator to ignore silently (other PDDL tools would choke on it).
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass, field
from typing import Union

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import issues as kinds
from vilain_tamp.symbolic.issues import shorten

MAX_DEPTH = 64

# Every character is whitespace or starts one of these, so `finditer` skips exactly the whitespace.
_TOKEN = re.compile(r";[^\n]*|\(|\)|[^ \t\r\n\f\v();]+")


class Positions:
    """Converts source offsets to 1-based (line, column) pairs."""

    def __init__(self, text: str) -> None:
        self.starts = [0] + [match.end() for match in re.finditer("\n", text)]  # offset of each line

    def at(self, offset: int) -> tuple[int, int]:
        line = bisect.bisect_right(self.starts, offset) - 1
        return line + 1, offset - self.starts[line] + 1


@dataclass(slots=True)
class Symbol:
    """A token that is not a parenthesis: a name, variable, keyword, number or junk."""

    text: str
    line: int
    column: int
    start: int
    end: int

    @property
    def lower(self) -> str:
        return self.text.lower()


@dataclass(slots=True)
class SList:
    """A parenthesised list; `closed` is False when the text ended before its ')'."""

    items: list["Node"]
    line: int
    column: int
    start: int
    end: int = -1
    closed: bool = True
    depth: int = 0

    @property
    def head(self) -> str | None:
        """The lower-cased first element when it is a symbol (`and`, `:init`, a predicate)."""
        if self.items and isinstance(self.items[0], Symbol):
            return self.items[0].lower
        return None

    @property
    def head_text(self) -> str:
        """The first element as written when it is a symbol (what `head` lower-cases), else ''."""
        if self.items and isinstance(self.items[0], Symbol):
            return self.items[0].text
        return ""


Node = Union[Symbol, SList]


@dataclass
class ReadResult:
    """The top-level forms of a text, plus structural issues (unbalanced, too deep)."""

    forms: list[Node] = field(default_factory=list)
    issues: list[Issue] = field(default_factory=list)
    unclosed: list[SList] = field(default_factory=list)  # outermost first
    extra_closers: list[Symbol] = field(default_factory=list)  # ')' with nothing to close


def source_of(node: Node, text: str) -> str:
    """The source text a node was read from (shortened for messages)."""
    end = node.end if node.end >= 0 else len(text)
    return shorten(text[node.start : end])


def read(text: str, max_depth: int = MAX_DEPTH) -> ReadResult:
    """Read all top-level forms of `text`; problems with the structure become issues.

    The loop is the reader's hot spot (a 1 MB problem has a quarter of a million tokens), so it
    skips whitespace by the pattern (`finditer` jumps over what matches no token) and finds lines
    with one `bisect` call per token instead of a `Positions.at` call.
    """
    starts = Positions(text).starts
    result = ReadResult()
    stack: list[SList] = []
    items = result.forms
    for match in _TOKEN.finditer(text):
        token = match.group()
        if token[0] == ";":
            continue
        start, end = match.span()
        line = bisect.bisect_right(starts, start)
        column = start - starts[line - 1] + 1
        if token == "(":
            node = SList([], line, column, start, depth=len(stack) + 1)
            if node.depth > max_depth:
                result.issues.append(
                    Issue(
                        kinds.TOO_LARGE,
                        f"parentheses are nested more than {max_depth} levels deep; "
                        "PDDL problems need only a few levels",
                        line,
                        column,
                        "(",
                    )
                )
                return result
            items.append(node)
            stack.append(node)
            items = node.items
        elif token == ")":
            if stack:
                closed = stack.pop()
                closed.end = end
                items = stack[-1].items if stack else result.forms
            else:
                result.extra_closers.append(Symbol(")", line, column, start, end))
        else:
            items.append(Symbol(token, line, column, start, end))
    for node in stack:
        node.closed = False
        node.end = len(text)
    result.unclosed = list(stack)
    return result
