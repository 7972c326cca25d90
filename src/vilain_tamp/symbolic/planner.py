"""Fast Downward as a subprocess: validated problem in, `PlannerResult` record out.

We run the driver script of the `up-fast-downward` wheel directly (no shell, our own Python, a
fresh temporary directory that is always removed) rather than through unified-planning's
engine API, because we need the planner's exit code and log verbatim: they become feedback for
the model. The planner's own limits (`--overall-time-limit`, CPU seconds, and
`--overall-memory-limit`) are backed by a wall-clock timeout on our side that kills the whole
process group, so a wedged planner cannot hang the pipeline.

The usual path skips the driver's two interpreter start-ups: the translator runs in-process and
the search binary straight after it, with the same options and limits (`fd_fast`); the driver
remains for large problems and as the fallback. Definitive answers are cached (`plan_cache`).

Budgets: Fast Downward's search is deterministic, but this build offers no bound on counted work
(its searches take `bound`, a bound on plan cost, and `max_time`; there is no limit on expansions
or evaluations), so the planner is bounded by time alone: its own CPU-time limit, which a loaded
machine hardly changes, and our wall-clock safety net behind it. Which of them ended a run is
recorded as data (`PlannerResult.limit`).
"""

from __future__ import annotations

import contextlib
import importlib.util
import math
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from vilain_tamp.contract.issues import Issue
from vilain_tamp.symbolic import fd_exit_codes as fd, fd_fast, issues as kinds, plan_cache
from vilain_tamp.symbolic.domain import Domain
from vilain_tamp.symbolic.planner_result import PlannerResult
from vilain_tamp.symbolic.plans import PlanStep, parse_plan_text, validate_plan
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem
from vilain_tamp.symbolic.search_choice import (
    AUTO_SEARCH,
    OPTIMAL_SEARCH,
    OPTIMAL_UP_TO_GOALS,
    SATISFICING_SEARCH,
    resolve_search,
)
from vilain_tamp.symbolic.validate import internal_error, validate_problem

DEFAULT_SEARCH = AUTO_SEARCH
#: CPU seconds (Fast Downward has no counted bound on its search, see the module docstring)
DEFAULT_TIME_LIMIT_S = 30.0
DEFAULT_MEMORY_LIMIT_MB = 2048
LOG_TAIL_LINES = 40

__all__ = [
    "AUTO_SEARCH", "DEFAULT_MEMORY_LIMIT_MB", "DEFAULT_SEARCH", "DEFAULT_TIME_LIMIT_S", "LOG_TAIL_LINES",
    "OPTIMAL_SEARCH", "OPTIMAL_UP_TO_GOALS", "PlannerResult", "SATISFICING_SEARCH", "fast_downward_command",
    "find_fast_downward", "plan", "resolve_search",
]  # the search names and PlannerResult re-exported: where callers have always found them


def find_fast_downward() -> Path | None:
    """The driver script `fast-downward.py` inside the installed up-fast-downward wheel."""
    spec = importlib.util.find_spec("up_fast_downward")  # finds the package without importing it
    if spec is None or not spec.submodule_search_locations:
        return None
    for location in spec.submodule_search_locations:
        driver = Path(location) / "downward" / "fast-downward.py"
        if driver.is_file():
            return driver
    return None


def fast_downward_command(
    driver: Path,
    domain_file: str,
    problem_file: str,
    plan_file: str,
    time_limit_s: float,
    memory_limit_mb: int,
    search: str,
) -> list[str]:
    """The argument vector (no shell) for one planner call."""
    return [
        sys.executable,
        str(driver),
        "--overall-time-limit",
        f"{max(1, math.ceil(time_limit_s))}s",
        "--overall-memory-limit",
        f"{int(memory_limit_mb)}M",
        "--plan-file",
        plan_file,
        domain_file,
        problem_file,
        "--search",
        search,
    ]


def _outer_timeout(time_limit_s: float) -> float:
    """Wall-clock safety net: FD's limit is CPU time, and start-up and translation come on top."""
    return 2.0 * max(1.0, math.ceil(time_limit_s)) + 15.0


def _tail(log: str, lines: int = LOG_TAIL_LINES) -> str:
    kept = [line[:300] for line in log.splitlines()[-lines:]]
    return "\n".join(kept)


def _error_lines(log: str) -> str:
    """The lines of a Fast Downward log that explain a failure: what came before the exit code."""
    lines = log.splitlines()
    end = max((i for i, line in enumerate(lines) if "exit code:" in line), default=len(lines))
    noise = ("INFO", "Peak memory", "Remove intermediate", "[t=", "Driver aborting")
    wanted = [line.strip() for line in lines[:end] if line.strip() and not line.startswith(noise)]
    return " | ".join(wanted[-8:])[:800] or "the planner log says nothing more"


def _check_arguments(time_limit_s: float, memory_limit_mb: int, search: str) -> None:
    if not isinstance(time_limit_s, (int, float)) or not time_limit_s > 0 or math.isinf(time_limit_s):
        raise ValueError(f"time_limit_s must be a positive number of seconds, got {time_limit_s!r}")
    if not isinstance(memory_limit_mb, int) or memory_limit_mb < 64:
        raise ValueError(f"memory_limit_mb must be an integer of at least 64, got {memory_limit_mb!r}")
    if not isinstance(search, str) or not search.strip() or "\x00" in search or len(search) > 2000:
        raise ValueError("search must be a non-empty Fast Downward search configuration such as 'astar(lmcut())'")


def plan(
    domain: Domain,
    problem: Problem | str | bytes,
    time_limit_s: float = DEFAULT_TIME_LIMIT_S,
    memory_limit_mb: int = DEFAULT_MEMORY_LIMIT_MB,
    search: str = DEFAULT_SEARCH,
    *,
    cross_check: bool = False,
    fast: bool = True,
    cache: bool = True,
) -> PlannerResult:
    """Validate a problem, and if it is valid, solve it with Fast Downward.

    Never raises for a bad problem: an invalid one comes back as status `invalid_input` with the
    validation issues and Fast Downward is not started. Raises `ValueError` only for bad
    arguments (limits, search), which are programming errors. `fast=False` forces the driver
    script (the reference path); `cache=False` asks the planner even for a question seen before.
    """
    _check_arguments(time_limit_s, memory_limit_mb, search)
    started = time.perf_counter()
    try:
        result = _plan(domain, problem, time_limit_s, memory_limit_mb, search, cross_check, fast, cache)
    except Exception as error:
        result = PlannerResult(
            fd.ERROR,
            exit_meaning="the planner wrapper failed before Fast Downward could report",
            issues=[internal_error("the planner wrapper", error)],
            search=search,
        )
    return replace(result, time_s=time.perf_counter() - started)


def _validated(domain: Domain, problem: Problem | str | bytes, cross_check: bool) -> tuple[Problem | None, list[Issue]]:
    if isinstance(problem, Problem):
        # A problem built in code has no source text; positions in our rendering would mislead.
        report = validate_problem(write_problem(problem), domain, cross_check=cross_check)
        return report.problem, [replace(issue, line=None, column=None) for issue in report.issues]
    report = validate_problem(problem, domain, cross_check=cross_check)
    return report.problem, list(report.issues)


def _plan(
    domain: Domain,
    problem: Problem | str | bytes,
    time_limit_s: float,
    memory_limit_mb: int,
    search: str,
    cross_check: bool,
    fast: bool = True,
    cache: bool = True,
) -> PlannerResult:
    checked, issues = _validated(domain, problem, cross_check)
    if checked is None:
        internal = any(issue.kind == kinds.INTERNAL_ERROR for issue in issues)
        return PlannerResult(
            fd.ERROR if internal else fd.INVALID_INPUT,
            exit_meaning=(
                f"Fast Downward was not started: the problem is invalid ({len(issues)} "
                f"issue{'s' if len(issues) != 1 else ''})"
            ),
            issues=issues,
            search=search,
        )
    driver = find_fast_downward()
    if driver is None:
        return PlannerResult(
            fd.ERROR,
            exit_meaning="Fast Downward was not started: it is not installed",
            issues=[
                Issue(
                    kinds.PLANNER_NOT_FOUND,
                    "cannot find Fast Downward: install the up-fast-downward package "
                    "(pip install up-fast-downward)",
                )
            ],
            search=search,
        )
    search = resolve_search(search, checked)
    problem_text = write_problem(checked)
    entry_key = plan_cache.key(domain.source, problem_text, search, time_limit_s, memory_limit_mb) if cache else None
    cached = plan_cache.get(entry_key)
    if cached is not None:
        return cached
    with tempfile.TemporaryDirectory(prefix="vilain-tamp-fd-") as work:
        Path(work, "domain.pddl").write_text(domain.source, encoding="utf-8")
        Path(work, "problem.pddl").write_text(problem_text, encoding="utf-8")
        outcome = None
        if fast and fd_fast.suitable(domain, checked):
            outcome = _run_fast(driver, Path(work), time_limit_s, memory_limit_mb, search)
        if outcome is None:
            command = fast_downward_command(
                driver, "domain.pddl", "problem.pddl", "sas_plan", time_limit_s, memory_limit_mb, search
            )
            outcome = _run(command, work, _outer_timeout(time_limit_s))
        code, log = outcome
        plan_text = _read_plan_file(Path(work))
    result = _interpret(domain, checked, search, time_limit_s, code, log, plan_text)
    plan_cache.put(entry_key, result)
    return result


def _run_fast(driver: Path, work: Path, time_limit_s: float, memory_limit_mb: int, search: str) -> tuple[int | None, str] | None:
    """Translator in-process, then the search binary with the driver's limits; None: use the driver."""
    binary = fd_fast.search_binary(driver)
    if binary is None:
        return None
    started = time.perf_counter()
    translation = fd_fast.translate(work, "domain.pddl", "problem.pddl", "output.sas")
    if translation is None:
        return None
    cpu_limit = fd_fast.search_time_limit(time_limit_s, translation.cpu_s)
    if cpu_limit <= 0:
        return fd_fast.TRANSLATE_OUT_OF_TIME, fd_fast.search_log(translation, "", None)
    wall_left = _outer_timeout(time_limit_s) - (time.perf_counter() - started)  # one budget for both parts
    if wall_left <= 0:
        return None, fd_fast.search_log(translation, "", None)
    code, output = _run(
        fd_fast.search_command(binary, search, "sas_plan"),
        str(work),
        wall_left,
        stdin=work / "output.sas",
        limits=(cpu_limit, memory_limit_mb),
    )
    code = None if code is None else fd_fast.driver_exit_code(code)
    return code, fd_fast.search_log(translation, output, code)


def _interpret(
    domain: Domain, checked: Problem, search: str, time_limit_s: float, code: int | None, log: str, plan_text: str | None
) -> PlannerResult:
    """The record of one finished (or stopped) planner run: status, plan, issues, log."""
    if code is None:
        return PlannerResult(
            fd.TIMEOUT,
            exit_meaning=(
                f"vilain-tamp stopped Fast Downward after {_outer_timeout(time_limit_s):.0f} s of wall-clock "
                f"time (its own limit is {max(1, math.ceil(time_limit_s))} s of CPU time)"
            ),
            log_tail=_tail(log),
            search=search,
            limit=fd.WALL_CLOCK_LIMIT,
        )
    entry = fd.describe(code)
    meaning = fd.exit_meaning(code)
    result_issues: list[Issue] = []
    steps: list[PlanStep] = []
    status = entry.status
    if status == fd.SOLVED:
        if plan_text is None:
            status = fd.ERROR
            meaning += "; but it wrote no plan file"
        else:
            parsed = parse_plan_text(plan_text, domain, checked)
            steps = parsed.steps
            result_issues.extend(parsed.issues)
            check = validate_plan(domain, checked, steps)
            if not check.valid:
                result_issues.append(
                    Issue(
                        kinds.PLAN_CHECK_FAILED,
                        f"Fast Downward's plan fails vilain-tamp's own plan check: {check.message}",
                    )
                )
    elif code == 31:
        result_issues.append(
            Issue(kinds.PLANNER_INPUT_ERROR, f"Fast Downward's translator rejected the problem: {_error_lines(log)}")
        )
    elif status == fd.ERROR:
        result_issues.append(Issue(kinds.PLANNER_ERROR, f"Fast Downward failed: {_error_lines(log)}"))
    return PlannerResult(
        status,
        steps=steps,
        exit_code=code,
        exit_meaning=meaning,
        issues=result_issues,
        log_tail=_tail(log),
        search=search,
        limit=fd.CPU_TIME_LIMIT if status == fd.TIMEOUT else None,
    )


def _run(
    command: list[str],
    work: str,
    timeout_s: float,
    stdin: Path | None = None,
    limits: tuple[int, int] | None = None,
) -> tuple[int | None, str]:
    """Run the planner in its own process group; (exit code, log), or (None, log) on our timeout.

    `limits` (CPU seconds, memory MB) are set on the started process as the driver sets them on
    its components; we set them from outside (prlimit) because a `preexec_fn` is unsafe in a
    process with threads.
    """
    with open(stdin, "rb") if stdin is not None else contextlib.nullcontext(subprocess.DEVNULL) as source:
        process = subprocess.Popen(
            command,
            cwd=work,
            stdin=source,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            errors="replace",
            start_new_session=True,  # its own process group, so translate/search die with it
        )
    if limits is not None:
        _limit(process.pid, *limits)
    try:
        log, _ = process.communicate(timeout=timeout_s)
        return process.returncode, log or ""
    except subprocess.TimeoutExpired:
        _kill_group(process)
        log, _ = process.communicate()
        return None, log or ""
    finally:
        if process.poll() is None:  # interrupted (e.g. KeyboardInterrupt): leave nothing running
            _kill_group(process)
            process.wait()


def _limit(pid: int, cpu_s: int, memory_mb: int) -> None:
    try:
        resource.prlimit(pid, resource.RLIMIT_CPU, (cpu_s, cpu_s + 1))
        memory = int(memory_mb) * 1024 * 1024
        resource.prlimit(pid, resource.RLIMIT_AS, (memory, memory))
    except (ProcessLookupError, PermissionError, ValueError, OSError):
        pass  # it has finished already, or the platform refuses: our wall-clock timeout remains


def _kill_group(process: subprocess.Popen[str]) -> None:
    try:
        os.killpg(process.pid, signal.SIGKILL)  # the group we created for this planner call only
    except (ProcessLookupError, PermissionError):
        pass


def _read_plan_file(work: Path) -> str | None:
    """The plan Fast Downward wrote; anytime portfolios write sas_plan.1, .2, ... (last is best)."""
    single = work / "sas_plan"
    if single.is_file():
        return single.read_text(encoding="utf-8", errors="replace")
    numbered = sorted(
        (path for path in work.glob("sas_plan.*") if path.suffix[1:].isdigit()),
        key=lambda path: int(path.suffix[1:]),
    )
    return numbered[-1].read_text(encoding="utf-8", errors="replace") if numbered else None
