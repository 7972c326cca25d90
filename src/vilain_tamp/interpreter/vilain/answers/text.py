"""What every reader of model answers shares: the error a model is shown, fences, strict JSON.

Model output is untrusted input. A reader either returns a checked value or raises
`AnswerError`, whose text is written for the model: it says what was wrong and what to answer
instead, so the conversation can ask once more (see `estimators.conversation`). The only
leniency is unwrapping a single Markdown code fence, because chat models add one even when
told not to and the fence carries no meaning.
"""

from __future__ import annotations

import json
import re
from typing import Any, Sequence

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic.guard import check_text
from vilain_tamp.symbolic.issues import shorten

MAX_ANSWER_CHARS = 200_000  # a section, problem or plan of this domain is a few kilobytes

_FENCE = re.compile(r"^[ \t]*(`{3,}|~{3,})[ \t]*([A-Za-z0-9_+\-]*)[ \t]*$", re.MULTILINE)


class AnswerError(ValueError):
    """An answer that cannot be used; `str(error)` is the explanation shown to the model.

    `issues` holds the validator's records when the answer was PDDL; `section` is the PDDL
    the answer contained, when one could be read, for the best-effort problem text.
    """

    def __init__(self, reason: str, issues: Sequence[Issue] = (), section: str | None = None) -> None:
        self.reason = reason
        self.issues = tuple(issues)
        self.section = section
        super().__init__(reason if not issues else reason + "\n" + describe_issues(issues))


class ReaderBug(RuntimeError):
    """The validator reported an internal error: a bug of ours, never shown to a model as its mistake."""


def describe_issue(issue: Issue) -> str:
    """One issue without line and column: they point into text the model never saw as a whole."""
    hint = f" (did you mean '{issue.suggestion}'?)" if issue.suggestion else ""
    quoted = issue.text and f"'{issue.text}'" in issue.message
    where = f" in `{shorten(issue.text, 60)}`" if issue.text and not quoted else ""
    return f"- {issue.kind}: {issue.message}{where}{hint}"


def describe_issues(issues: Sequence[Issue], limit: int = 12) -> str:
    """The issues for the model, one a line, the first `limit` of them and how many more."""
    lines = [describe_issue(issue) for issue in issues[:limit]]
    if len(issues) > limit:
        lines.append(f"- ... and {len(issues) - limit} more")
    return "\n".join(lines)


def strip_fences(text: str) -> str:
    """The content of the one fenced block in `text`, or `text` itself when it has no fence.

    Prose around a single fence is dropped (it is the model talking about its answer); two or
    more fenced blocks are ambiguous and rejected.
    """
    if not isinstance(text, str):
        raise AnswerError(f"the answer is not text but {type(text).__name__}")
    if len(text) > MAX_ANSWER_CHARS:
        raise AnswerError(f"the answer is {len(text):,} characters long; a complete answer needs a few thousand")
    fences = list(_FENCE.finditer(text))
    if not fences:
        return text.strip()
    if len(fences) == 1:
        raise AnswerError("the answer opens a ``` code block and never closes it")
    if len(fences) > 2:
        raise AnswerError("the answer has several code blocks; give exactly one answer")
    opening, closing = fences
    if opening.group(1)[0] != closing.group(1)[0] or closing.group(2):
        raise AnswerError("the answer's code block is not closed by a matching ``` line")
    return text[opening.end() : closing.start()].strip()


def guarded_text(text: str) -> str:
    """The answer text once the guard (size, binary junk) let it through; AnswerError otherwise."""
    guarded = check_text(text, MAX_ANSWER_CHARS, what="answer")
    if guarded.text is None:
        raise AnswerError("the answer cannot be read", guarded.issues)
    return guarded.text


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a number JSON allows")


def parse_json(text: str) -> Any:
    """Strict JSON (no NaN or Infinity), fences removed; the error names the position."""
    body = guarded_text(strip_fences(text))
    if not body:
        raise AnswerError("the answer is empty; expected JSON")
    try:
        return json.loads(body, parse_constant=_refuse_constant)
    except json.JSONDecodeError as error:
        start = body[:60]
        raise AnswerError(
            f"the answer is not valid JSON ({error.msg} at line {error.lineno} column {error.colno}); "
            f"it starts with {start!r}"
        ) from None
    except (ValueError, RecursionError) as error:
        raise AnswerError(f"the answer is not usable JSON ({error})") from None
