"""Issues: the structured record of everything wrong with a piece of PDDL (or a plan).

Text written by a model is untrusted, so every reader of the symbolic layer answers bad input with
a list of `Issue` records instead of raising, and the task planner's feedback carries them to the
reviser. The record lives here, below every layer that writes or reads it; its kinds, and the
rendering of many, are symbolic/issues.py's. Text for people and for language models is rendered
from these records, never parsed back.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from vilain_tamp.contract.measures import read_text, read_whole

__all__ = ["Issue"]


@dataclass(frozen=True)
class Issue:
    """One thing wrong with an input: what (`kind`, one of symbolic/issues.py's kinds, and
    `message`), where (1-based `line` and `column`, the offending `text`) and what could replace
    the text (`suggestion`)."""

    kind: str
    message: str
    line: int | None = None
    column: int | None = None
    text: str | None = None
    suggestion: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "message": self.message, "line": self.line, "column": self.column,
                "text": self.text, "suggestion": self.suggestion}

    @staticmethod
    def from_dict(data: Any, where: str) -> "Issue":
        if not isinstance(data, Mapping):
            raise ValueError(f"{where}: expected an issue (an object with kind and message), got {type(data).__name__}")
        kind = read_text(data.get("kind"), f"{where}.kind")
        if not kind:
            raise ValueError(f"{where}.kind: expected the issue's kind (text), got {data.get('kind')!r}")
        return Issue(kind, read_text(data.get("message"), f"{where}.message") or "",
                            read_whole(data.get("line"), f"{where}.line"), read_whole(data.get("column"), f"{where}.column"),
                            read_text(data.get("text"), f"{where}.text"),
                            read_text(data.get("suggestion"), f"{where}.suggestion"))

    def render(self, source: str | None = None) -> str:
        """Render like a compiler diagnostic: `file:line:col: kind: message (did you mean 'x'?)`."""
        where = []
        if source:
            where.append(source)
        if self.line is not None:
            where.append(str(self.line))
            if self.column is not None:
                where.append(str(self.column))
        prefix = ":".join(where) + ": " if where else ""
        hint = f" (did you mean '{self.suggestion}'?)" if self.suggestion else ""
        return f"{prefix}{self.kind}: {self.message}{hint}"
