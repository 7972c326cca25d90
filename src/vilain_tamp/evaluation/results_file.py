"""results.jsonl: the sweep's durable log, one line per finished episode.

Only the parent process of one sweep writes it, one whole line at a time, flushed and fsynced
before the next episode is counted, so a run killed at any moment loses at most the episodes in
flight. One sweep at a time: `SweepLock` holds an exclusive `flock` on OUT/.lock (with the
holder's PID written in it) while a sweep or a rebuild runs, and a second one is refused naming
that PID; the kernel drops the lock when its process ends, so a lock file left by a dead process
blocks nothing. A line that does not read (a torn last write, a hand edit, a repeat) is reported
and skipped; the good lines around it are kept, the next append starts on a fresh line so it
cannot be glued to the torn one, and a resumed sweep moves such lines into results.jsonl.torn
(`repair_results`), so the file is clean again.
"""

from __future__ import annotations

import json
import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from vilain_tamp.errors import InputError
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.result_line import ResultLine

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX: sweeps are not locked
    fcntl = None  # type: ignore[assignment]  # not POSIX: checked before use, sweeps are then not locked

RESULTS_NAME = "results.jsonl"
LOCK_NAME = ".lock"
TORN_SUFFIX = ".torn"


@dataclass(frozen=True)
class SkippedLine:
    """A line of results.jsonl that was not used, and why."""

    number: int  # from 1
    reason: str

    def message(self, path: Path, outcome: str = "skipped") -> str:
        return f"{path} line {self.number}: {self.reason}; {outcome}"


@dataclass
class ReadResults:
    """The usable lines (first occurrence of each key, in file order) and the skipped ones."""

    lines: list[ResultLine] = field(default_factory=list)
    skipped: list[SkippedLine] = field(default_factory=list)

    def by_key(self) -> dict[EpisodeKey, ResultLine]:
        return {line.key: line for line in self.lines}


def read_results(path: Path) -> ReadResults:
    """Read every line that parses; a missing file reads as empty."""
    if not path.exists():
        return ReadResults()
    return _read(path.read_bytes().split(b"\n"))[0]


def _read(raws: list[bytes]) -> tuple[ReadResults, list[int]]:
    """The results of these lines, and the numbers (from 1) of the lines used."""
    out = ReadResults()
    used: list[int] = []
    seen: dict[EpisodeKey, int] = {}
    for number, raw in enumerate(raws, start=1):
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
        used.append(number)
        out.lines.append(line)
    return out, used


def repair_results(path: Path) -> list[SkippedLine]:
    """Move every line `read_results` skips into `path` + ".torn"; keep the others, byte for byte.

    The moved lines are appended to the .torn file (fsynced) before results.jsonl is replaced
    (atomically, by rename), so a kill at any moment loses no line. Call it while holding the
    sweep's lock. Returns the lines moved (numbered as they were).
    """
    if not path.exists():
        return []
    raws = path.read_bytes().split(b"\n")
    results, used = _read(raws)
    if not results.skipped:
        return []
    with path.with_name(path.name + TORN_SUFFIX).open("ab") as torn:
        for skipped in results.skipped:
            torn.write(raws[skipped.number - 1] + b"\n")
        torn.flush()
        os.fsync(torn.fileno())
    clean = path.with_name(path.name + ".tmp")
    with clean.open("wb") as handle:
        handle.write(b"".join(raws[number - 1] + b"\n" for number in used))
        handle.flush()
        os.fsync(handle.fileno())
    clean.replace(path)
    _fsync_directory(path.parent)
    return results.skipped


def _fsync_directory(folder: Path) -> None:
    try:
        descriptor = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - a platform without directory descriptors
        return
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


class SweepLock:
    """An exclusive lock on a sweep directory (OUT/.lock), held by one process at a time.

    Re-entrant within a process (the CLI holds it around the sweep and the rebuild, `run_sweep`
    takes it too). A second process is refused with an `InputError` naming the holder's PID.
    """

    _held: dict[Path, list[int]] = {}  # resolved lock path -> [descriptor, depth]
    _guard = threading.Lock()

    def __init__(self, out: Path) -> None:
        self.out = Path(out)
        self.path = self.out / LOCK_NAME

    def __enter__(self) -> "SweepLock":
        self.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()

    def acquire(self) -> None:
        if fcntl is None:  # pragma: no cover
            return
        self.out.mkdir(parents=True, exist_ok=True)
        key = self.path.resolve()
        with self._guard:
            held = self._held.get(key)
            if held is not None:
                held[1] += 1
                return
            descriptor = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(descriptor)
                holder = _holder(self.path)
                raise InputError(f"{self.out} is in use by another sweep (PID {holder}, lock file {self.path}): "
                                 "wait for it to finish, or choose another --out") from None
            os.ftruncate(descriptor, 0)
            os.pwrite(descriptor, f"{os.getpid()}\n".encode(), 0)
            os.fsync(descriptor)
            self._held[key] = [descriptor, 1]

    def release(self) -> None:
        if fcntl is None:  # pragma: no cover
            return
        key = self.path.resolve()
        with self._guard:
            held = self._held.get(key)
            if held is None:
                return
            held[1] -= 1
            if held[1] == 0:
                del self._held[key]
                os.close(held[0])  # the file stays: removing it would let two processes lock two files


def _holder(path: Path) -> str:
    """The PID the holder wrote (it writes it just after locking: wait a moment for it)."""
    for _ in range(50):
        try:
            text = path.read_text(encoding="utf-8", errors="replace").strip()
        except OSError:
            text = ""
        if text:
            return text[:20]
        time.sleep(0.02)
    return "unknown"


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
