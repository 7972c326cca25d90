"""The contract every fuzz input is held to, and the tally that `make fuzz` prints.

One generated input is one `Case`. Inside it the test calls product code in-process
(`Case.call`), through the CLI's `main(argv)` (`Case.cli`) or as a real process
(`Case.process`). Whatever happens is sorted into the four outcomes the issue asks to count:

- traceback: an exception that is not one of the documented input errors, a "Traceback" on a
  stream, or a crash the product swallowed and reported as an `internal_error`;
- hang: the call ran past its deadline plus a margin (a watchdog interrupts it);
- secret: the fake API key, or a long piece of it, in a file written under the case's folders;
- violation: any other breach (exit code not 0/1/2, more than one line of error on exit 2,
  output written on failure, the key in printed output or returned records, ...).

When the case ends, its counts go into `tally.TALLY` (per kind), which the fuzz conftest prints
and writes as JSON. Under `make test` a case with any problem fails the test at once with every
problem listed, so Hypothesis shrinks it to a small reproducer; under `make fuzz` (collect mode)
the test goes on and fails after its last example.
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import sys
import threading
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Sequence

from hypothesis import event

from tests.fuzz.tally import COLLECT, KINDS, OUTCOMES, TALLY, Tally

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src" / "vilain_tamp"
DATA = SRC / "data"
VENV_CLI = ROOT / ".venv" / "bin" / "vilain-tamp"

# --- the watchdog -----------------------------------------------------------------------------


class FuzzHang(BaseException):
    """Raised into a call that ran past its deadline; a BaseException so `except Exception` in the
    product cannot swallow it."""


@contextlib.contextmanager
def watchdog(seconds: float) -> Iterator[None]:
    """Interrupt the block with `FuzzHang` after `seconds` (SIGALRM; only in the main thread)."""
    if threading.current_thread() is not threading.main_thread() or not hasattr(signal, "setitimer"):
        yield
        return

    def fire(signum: int, frame: Any) -> None:
        raise FuzzHang(f"still running after {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, fire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


# --- one input --------------------------------------------------------------------------------


@dataclass
class Problem:
    """One thing wrong with a case; `site` groups equal problems in the summary."""

    site: str
    message: str


def crash_site(error: BaseException) -> str:
    """`Type at file.py:line` of the innermost frame in vilain_tamp (else the innermost at all)."""
    frames = traceback.extract_tb(error.__traceback__)
    ours = [f for f in frames if "/vilain_tamp/" in f.filename]
    frame = (ours or frames or [None])[-1]
    where = f" at {frame.filename.rsplit('/vilain_tamp/', 1)[-1]}:{frame.lineno}" if frame is not None else ""
    return f"{type(error).__name__}{where}"


def key_fragments(key: str) -> list[str]:
    """The key and long pieces of it: any of them in a file is a leak."""
    pieces = {key}
    if len(key) >= 24:
        pieces |= {key[-12:], key[:16], key[8:24]}
    return sorted(pieces, key=len, reverse=True)


@dataclass
class CliResult:
    code: int | None
    stdout: str
    stderr: str
    elapsed_s: float


class Case:
    """One generated input and everything observed while running it (a context manager)."""

    def __init__(self, kind: str, sample: Any, *, tally: Tally | None = None) -> None:
        if kind not in KINDS:
            raise ValueError(f"unknown fuzz kind {kind!r}")
        self.kind = kind
        self.tally = TALLY if tally is None else tally  # the contract's own tests count elsewhere
        self.sample = sample if isinstance(sample, str) else repr(sample)
        self.tracebacks: list[Problem] = []
        self.hangs: list[Problem] = []
        self.secrets: list[Problem] = []
        self.violations: list[Problem] = []
        self.elapsed_s = 0.0
        self._began = 0.0

    # recording
    def traceback(self, site: str, message: str) -> None:
        self.tracebacks.append(Problem(site, message))

    def hang(self, site: str, message: str) -> None:
        self.hangs.append(Problem(site, message))

    def secret(self, site: str, message: str) -> None:
        self.secrets.append(Problem(site, message))

    def violation(self, site: str, message: str) -> None:
        self.violations.append(Problem(site, message))

    def check(self, condition: bool, site: str, message: str) -> bool:
        """A violation unless `condition`; returns `condition`."""
        if not condition:
            self.violation(site, message)
        return condition

    @property
    def failed(self) -> bool:
        return any(getattr(self, outcome) for outcome in OUTCOMES)

    def __enter__(self) -> "Case":
        self._began = time.perf_counter()
        return self

    def __exit__(self, kind: type | None, error: BaseException | None, tb: Any) -> bool:
        self.elapsed_s = time.perf_counter() - self._began
        if error is not None and not isinstance(error, (AssertionError, KeyboardInterrupt)):
            # an exception out of the test's own code, outside call()/cli(): still the product's
            self.traceback(crash_site(error), f"{type(error).__name__}: {error}")
        self.tally.add(self)
        if self.failed and not (COLLECT and self.tally is TALLY):
            lines = [f"{self.kind} fuzz contract broken for input {self.sample[:300]!r}:"]
            for outcome in OUTCOMES:
                lines += [f"  {outcome[:-1]}: {p.site}: {p.message[:2000]}" for p in getattr(self, outcome)]
            raise AssertionError("\n".join(lines)) from (error if isinstance(error, Exception) else None)
        return False

    # running things
    def call(self, function: Callable[..., Any], *args: Any, allowed: tuple[type[BaseException], ...] = (),
             deadline_s: float = 10.0, margin_s: float = 5.0, **kwargs: Any) -> Any:
        """`function(*args, **kwargs)`: its result, or the allowed exception it raised (returned).

        Any other exception is a traceback, running past `deadline_s + margin_s` a hang; both
        return None.
        """
        began = time.perf_counter()
        name = getattr(function, "__qualname__", str(function))
        try:
            with watchdog(deadline_s + margin_s):
                result = function(*args, **kwargs)
            _event(f"{name} -> {type(result).__name__}")
            return result
        except FuzzHang as error:
            self.hang(name, str(error))
        except allowed as error:
            _event(f"{name} -> {type(error).__name__}")
            return error
        except Exception as error:  # noqa: BLE001 - sorting exceptions is the point
            self.traceback(crash_site(error), f"{type(error).__name__}: {error}\n{_format(error)}")
        finally:
            took = time.perf_counter() - began
            if took > deadline_s + margin_s and not self.hangs:
                self.hang(name, f"took {took:.1f} s")
        return None

    def cli(self, argv: Sequence[str], *, outputs: Iterable[Path] = (), written_ok: Iterable[int] = (0,),
            deadline_s: float = 30.0, margin_s: float = 10.0, key: str | None = None) -> CliResult:
        """`vilain-tamp ARGV` in this process through the CLI's `main(argv)`, held to the CLI contract.

        `outputs` are the files and folders the command may write; they must not exist after an
        exit code outside `written_ok`. With `key`, the key may appear in neither stream.
        """
        from vilain_tamp.cli import main

        out, err = io.StringIO(), io.StringIO()
        code: int | None = None
        began = time.perf_counter()
        try:
            with watchdog(deadline_s + margin_s), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                try:
                    code = main(list(argv))
                except SystemExit as leaving:  # argparse errors and --help
                    code = leaving.code if isinstance(leaving.code, int) else (0 if leaving.code is None else 1)
        except FuzzHang as error:
            self.hang(f"vilain-tamp {argv[0]}", str(error))
        except Exception as error:  # noqa: BLE001 - main() let an exception out: a traceback
            self.traceback(crash_site(error), f"vilain-tamp {argv[0]}: {type(error).__name__}: {error}\n{_format(error)}")
        result = CliResult(code, out.getvalue(), err.getvalue(), time.perf_counter() - began)
        _event(f"vilain-tamp {argv[0]} -> exit {code}")
        if code is not None:
            self._check_cli(argv[0], result, outputs, written_ok, key)
        return result

    def process(self, argv: Sequence[str], *, outputs: Iterable[Path] = (), written_ok: Iterable[int] = (0,),
                deadline_s: float = 60.0, margin_s: float = 10.0, env: dict[str, str] | None = None,
                cwd: Path | None = None, key: str | None = None) -> CliResult:
        """`vilain-tamp ARGV` as a real process (the console script), held to the same contract."""
        command = [str(VENV_CLI) if VENV_CLI.exists() else sys.executable, *([] if VENV_CLI.exists() else
                   ["-m", "vilain_tamp"]), *argv]
        environment = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"), **(env or {})}
        began = time.perf_counter()
        try:
            done = subprocess.run(command, capture_output=True, timeout=deadline_s + margin_s, env=environment,
                                  cwd=cwd, stdin=subprocess.DEVNULL)
        except subprocess.TimeoutExpired:
            self.hang(f"vilain-tamp {argv[0]} (process)", f"still running after {deadline_s + margin_s:g} s")
            return CliResult(None, "", "", time.perf_counter() - began)
        result = CliResult(done.returncode, done.stdout.decode("utf-8", "replace"),
                           done.stderr.decode("utf-8", "replace"), time.perf_counter() - began)
        self._check_cli(f"{argv[0]} (process)", result, outputs, written_ok, key)
        return result

    def _check_cli(self, command: str, result: CliResult, outputs: Iterable[Path], written_ok: Iterable[int],
                   key: str | None) -> None:
        site = f"vilain-tamp {command}"
        for name, text in (("stderr", result.stderr), ("stdout", result.stdout)):
            if "Traceback (most recent call last)" in text:
                self.traceback(f"{site}: traceback on {name}", text[-3000:])
            if "internal error in" in text or '"internal_error"' in text:
                self.traceback(f"{site}: internal_error on {name}", text[-3000:])
        if result.code not in (0, 1, 2):
            self.violation(f"{site}: exit code {result.code}", result.stderr[-1000:])
        if result.code == 2:
            lines = result.stderr.strip().splitlines()
            self.check(len(lines) == 1, f"{site}: exit 2 without exactly one line of error",
                       f"{len(lines)} lines: {result.stderr[:1000]!r}")
        if result.code not in set(written_ok):
            for path in outputs:
                if path.exists():
                    what = sorted(p.name for p in path.rglob("*"))[:10] if path.is_dir() else path.name
                    self.violation(f"{site}: output written on failure (exit {result.code})", f"{path}: {what}")
        if key is not None:
            for name, text in (("stderr", result.stderr), ("stdout", result.stdout)):
                if any(piece in text for piece in key_fragments(key)):
                    self.violation(f"{site}: API key on {name}", "the key (or a piece) was printed")

    def scan_for_key(self, key: str, *roots: Path) -> None:
        """A secret for every file under `roots` holding the key or a long piece of it."""
        pieces = [piece.encode("utf-8") for piece in key_fragments(key)]
        for root in roots:
            if not root.exists():
                continue
            for path in [root] if root.is_file() else sorted(p for p in root.rglob("*") if p.is_file()):
                data = path.read_bytes()
                if any(piece in data for piece in pieces):
                    self.secret(f"key in a written {path.suffix or path.name} file", str(path))

    def scan_text_for_key(self, key: str, where: str, text: str) -> None:
        """A violation when `text` (a returned record, an error message) holds the key."""
        if any(piece in text for piece in key_fragments(key)):
            self.violation(f"API key in {where}", text[:300])


def _event(label: str) -> None:
    """A Hypothesis event (shown by --hypothesis-show-statistics): how far inputs get."""
    try:
        event(label)
    except Exception:  # noqa: BLE001 - outside a Hypothesis test there is nothing to tell
        pass


def _format(error: BaseException) -> str:
    """The innermost frames of the product's traceback (this module's own frame left out)."""
    frames = [f for f in traceback.extract_tb(error.__traceback__) if f.filename != __file__]
    return "".join(traceback.format_list(frames[-6:]))
