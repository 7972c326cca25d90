"""Fast Downward's fast path: its translator in our process, then its search binary directly.

Why: a driver call (`fast-downward.py`) costs about 0.25 s, almost all of it starting two Python
interpreters (driver, then translator) and importing the translator; the search itself takes
milliseconds here. The fast path runs the very same translator code (the `fast_downward.translate`
package that up-fast-downward depends on; a test checks it matches the build's copy file for
file) in-process, then the build's `downward` binary on the SAS file with the options the driver
would pass, so results are the driver's. The driver stays the fallback: for a problem whose
grounding could be large (the in-process translator has no CPU or memory limit of its own), when
the translator is missing, or when it fails in any unexpected way.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.problem.value import Problem

# A bound on the candidate action instances (the product of each parameter's domain, summed over
# the actions). Well above any kitchen problem (the 8-food family has a few thousand) and small
# enough that translating it takes well under a second, so no limit is needed in-process.
MAX_GROUNDINGS = 100_000
TRANSLATE_OUT_OF_TIME = 21  # the driver's code when the translator used up the time limit
SEARCH_BINARY = Path("builds") / "release" / "bin" / "downward"
DISABLE_VARIABLE = "VILAIN_FD_DRIVER"  # set to 1 to always use the driver

_LOCK = threading.Lock()  # the translator keeps its options and counters in module globals
_translator: ModuleType | None = None
_translator_failed = False


@dataclass(frozen=True)
class Translation:
    """What the in-process translator did: the log it printed and the CPU seconds it took."""

    log: str
    cpu_s: float


def enabled() -> bool:
    """False when the user asked for the driver (environment variable VILAIN_FD_DRIVER=1)."""
    return os.environ.get(DISABLE_VARIABLE, "").strip() not in ("1", "true", "yes")


def search_binary(driver: Path) -> Path | None:
    """The `downward` search binary of the build beside the driver script."""
    binary = driver.parent / SEARCH_BINARY
    return binary if binary.is_file() and os.access(binary, os.X_OK) else None


def grounding_estimate(domain: Domain, problem: Problem) -> int:
    """An upper bound on the action instances the translator may consider (cheap, no grounding)."""
    counts: dict[str, int] = {}
    total = 0
    for action in domain.actions.values():
        product = 1
        for param in action.params:
            if param.type not in counts:
                counts[param.type] = len(problem.objects_of_type(domain, param.type)) + sum(
                    1 for kind in domain.constants.values() if domain.is_subtype(kind, param.type)
                )
            product *= counts[param.type]
        total += product
    return total


def suitable(domain: Domain, problem: Problem) -> bool:
    """Whether this problem may take the fast path (small enough to translate without limits)."""
    return enabled() and not _translator_failed and grounding_estimate(domain, problem) <= MAX_GROUNDINGS


def _load_translator() -> ModuleType | None:
    global _translator, _translator_failed
    if _translator is None and not _translator_failed:
        try:
            from fast_downward.translate import main as translator_main  # ~60 ms, once per process

            _translator = translator_main
        except Exception:  # not installed or broken: the driver path remains
            _translator_failed = True
    return _translator


def preload() -> None:
    """Import the translator now (a fork server's children then start with it loaded)."""
    if _load_translator() is not None:
        from fast_downward.translate import options, pddl_parser  # noqa: F401


def translate(work: Path, domain_file: str, problem_file: str, sas_file: str) -> Translation | None:
    """Run the translator on files in `work`, writing `sas_file`; None means "use the driver".

    A parse error or any other failure returns None too: the driver then reports it with its own
    exit code and message, exactly as before.
    """
    translator: Any = _load_translator()  # the translator's module: its per-call counters are set below
    if translator is None:
        return None
    from fast_downward.translate import options
    from fast_downward.translate.pddl_parser import warning

    log = io.StringIO()
    with _LOCK:
        translator.simplified_effect_condition_counter = 0  # per-call statistics, as in a fresh process
        translator.added_implied_precondition_counter = 0
        warning.printed_warnings.clear()
        started = time.process_time()
        try:
            options.set_options(
                [str(work / domain_file), str(work / problem_file), "--sas-file", str(work / sas_file)]
            )
            with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
                translator.main()
        except BaseException as error:  # SystemExit, ParseError, MemoryError, bugs: all go to the driver
            if isinstance(error, KeyboardInterrupt):
                raise
            return None
        finally:
            options.options = None
        cpu_s = time.process_time() - started
    if not (work / sas_file).is_file():
        return None
    return Translation(log.getvalue(), cpu_s)


def search_time_limit(time_limit_s: float, translate_cpu_s: float) -> int:
    """The search's CPU limit as the driver computes it: the overall limit less what translation used."""
    overall = max(1, math.ceil(time_limit_s))
    return int(max(0.0, overall - translate_cpu_s) + 0.001)


def search_command(binary: Path, search: str, plan_file: str) -> list[str]:
    """The search binary's argument vector, as the driver builds it for `--search S`."""
    return [str(binary), "--search", search, "--internal-plan-file", plan_file]


def driver_exit_code(code: int) -> int:
    """The driver passes a search killed by signal N on as `sys.exit(-N)`, i.e. status 256 - N."""
    return 256 + code if code < 0 else code


def search_log(translation: Translation, search_output: str, code: int | None) -> str:
    """A log shaped like the driver's, so the tail and error lines read the same."""
    parts = [
        "INFO     Running translator (in-process).",
        translation.log.rstrip("\n"),
        "translate exit code: 0",
        "",
        "INFO     Running search (release).",
        search_output.rstrip("\n"),
    ]
    if code is not None:
        parts.append(f"search exit code: {code}")
    return "\n".join(parts) + "\n"
