"""results.jsonl: the sweep's durable log, one line per finished episode.

Only the parent process writes it, one whole line at a time, flushed and fsynced before the
next episode is counted, so a run killed at any moment loses at most the episodes in flight. A
line that does not read (a torn last write, a hand edit) is reported and skipped; the good
lines around it are kept, and the next append starts on a fresh line so it cannot be glued to
the torn one.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.result_line import ResultLine

RESULTS_NAME = "results.jsonl"


@dataclass(frozen=True)
class SkippedLine:
    """A line of results.jsonl that was not used, and why."""

    number: int  # from 1
    reason: str

    def message(self, path: Path) -> str:
        return f"{path} line {self.number}: {self.reason}; skipped"


@dataclass
class ReadResults:
    """The usable lines (first occurrence of each key, in file order) and the skipped ones."""

    lines: list[ResultLine] = field(default_factory=list)
    skipped: list[SkippedLine] = field(default_factory=list)

    def by_key(self) -> dict[EpisodeKey, ResultLine]:
        return {line.key: line for line in self.lines}


def read_results(path: Path) -> ReadResults:
    """Read every line that parses; a missing file reads as empty."""
    out = ReadResults()
    if not path.exists():
        return out
    seen: dict[EpisodeKey, int] = {}
    for number, raw in enumerate(path.read_bytes().split(b"\n"), start=1):
        if not raw.strip():
            continue
        try:
            line = ResultLine.from_dict(json.loads(raw.decode("utf-8")))
        except UnicodeDecodeError:
            out.skipped.append(SkippedLine(number, "not UTF-8 text"))
            continue
        except json.JSONDecodeError as error:
            out.skipped.append(SkippedLine(number, f"not valid JSON ({error.msg}, column {error.colno})"))
            continue
        except (ValueError, TypeError) as error:
            out.skipped.append(SkippedLine(number, f"not a result line ({error})"))
            continue
        if line.key in seen:
            out.skipped.append(SkippedLine(number, f"repeats the episode of line {seen[line.key]} ({line.key.slug()})"))
            continue
        seen[line.key] = number
        out.lines.append(line)
    return out


class ResultsAppender:
    """Appends lines durably: write, flush, fsync, one line per call."""

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        needs_newline = path.exists() and path.stat().st_size > 0 and _last_byte(path) != b"\n"
        self._handle = path.open("a", encoding="utf-8")
        if needs_newline:
            self._write("\n")

    def append(self, line: ResultLine) -> None:
        self._write(json.dumps(line.to_dict(), ensure_ascii=False) + "\n")

    def _write(self, text: str) -> None:
        self._handle.write(text)
        self._handle.flush()
        os.fsync(self._handle.fileno())

    def close(self) -> None:
        self._handle.close()

    def __enter__(self) -> "ResultsAppender":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _last_byte(path: Path) -> bytes:
    with path.open("rb") as handle:
        handle.seek(-1, os.SEEK_END)
        return handle.read(1)
