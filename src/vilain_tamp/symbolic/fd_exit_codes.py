"""Fast Downward's exit codes, in words, and what each means for us.

The meaning text is fed back to a language model that has to revise its problem, so it says
what happened in plain terms ("the search proved that no plan exists") rather than the
constant's name alone. Codes as documented at fast-downward.org (documentation/exit-codes)
and in the driver's `returncodes.py` of the bundled planner.
"""

from __future__ import annotations

import signal
from dataclasses import dataclass

# Planner result statuses.
SOLVED = "solved"
UNSOLVABLE = "unsolvable"  # proved: no plan exists
UNSOLVED = "unsolved"  # an incomplete search gave up without a plan; one may still exist
TIMEOUT = "timeout"
OUT_OF_MEMORY = "out_of_memory"
INVALID_INPUT = "invalid_input"  # our validation (or Fast Downward's translator) rejected the problem
ERROR = "error"  # the planner failed for a reason that is not the problem's fault

STATUSES = (SOLVED, UNSOLVABLE, UNSOLVED, TIMEOUT, OUT_OF_MEMORY, INVALID_INPUT, ERROR)

# Which time limit ended a run (`PlannerResult.limit`): Fast Downward's own CPU-time limit, or the
# wall-clock safety net around it (the same word as contract/budgets.py WALL_CLOCK_LIMIT).
CPU_TIME_LIMIT = "cpu_time_limit"
WALL_CLOCK_LIMIT = "wall_clock_limit"


@dataclass(frozen=True)
class ExitCode:
    code: int
    name: str
    status: str
    meaning: str


_CODES = [
    ExitCode(0, "SUCCESS", SOLVED, "the planner found a plan"),
    ExitCode(1, "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY", SOLVED,
             "a plan was found, but a later search of the portfolio ran out of memory"),
    ExitCode(2, "SEARCH_PLAN_FOUND_AND_OUT_OF_TIME", SOLVED,
             "a plan was found, but a later search of the portfolio ran out of time"),
    ExitCode(3, "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY_AND_TIME", SOLVED,
             "a plan was found, but later searches of the portfolio ran out of memory and time"),
    ExitCode(10, "TRANSLATE_UNSOLVABLE", UNSOLVABLE,
             "the translator proved the problem unsolvable: the goal cannot be reached from the initial "
             "state with the actions of the domain, even ignoring delete effects"),
    ExitCode(11, "SEARCH_UNSOLVABLE", UNSOLVABLE,
             "the search proved that no plan exists: no sequence of actions reaches the goal from the "
             "initial state"),
    ExitCode(12, "SEARCH_UNSOLVED_INCOMPLETE", UNSOLVED,
             "the search ended without finding a plan, but it is incomplete, so a plan may still exist"),
    ExitCode(13, "SEARCH_UNSOLVABLE_WITHIN_BOUND", UNSOLVABLE,
             "the search proved that no plan exists within the cost bound"),
    ExitCode(20, "TRANSLATE_OUT_OF_MEMORY", OUT_OF_MEMORY,
             "the translator ran out of memory before the search started (the problem is too big to ground)"),
    ExitCode(21, "TRANSLATE_OUT_OF_TIME", TIMEOUT,
             "the translator ran out of time before the search started (the problem is too big to ground "
             "within the time limit)"),
    ExitCode(22, "SEARCH_OUT_OF_MEMORY", OUT_OF_MEMORY,
             "the search ran out of memory without finding a plan"),
    ExitCode(23, "SEARCH_OUT_OF_TIME", TIMEOUT,
             "the search ran out of time without finding a plan; the problem may be solvable with more "
             "time, or unsolvable in a way the planner could not prove quickly"),
    ExitCode(24, "SEARCH_OUT_OF_MEMORY_AND_TIME", TIMEOUT,
             "the searches of the portfolio ran out of memory and time without finding a plan"),
    ExitCode(30, "TRANSLATE_CRITICAL_ERROR", ERROR, "the translator crashed (a bug or resource problem in the planner)"),
    ExitCode(31, "TRANSLATE_INPUT_ERROR", INVALID_INPUT,
             "the translator rejected the PDDL input (syntax or semantic error in the domain or problem)"),
    ExitCode(32, "SEARCH_CRITICAL_ERROR", ERROR, "the search crashed (a bug or resource problem in the planner)"),
    ExitCode(33, "SEARCH_INPUT_ERROR", ERROR,
             "the search rejected its input or options (for example a malformed search configuration)"),
    ExitCode(34, "SEARCH_UNSUPPORTED", ERROR,
             "the search configuration does not support a feature this task uses (for example the "
             "heuristic does not support negative preconditions or conditional effects)"),
    ExitCode(35, "DRIVER_CRITICAL_ERROR", ERROR, "the Fast Downward driver failed (a bug or an environment problem)"),
    ExitCode(36, "DRIVER_INPUT_ERROR", ERROR,
             "the Fast Downward driver rejected its command line (for example a malformed option)"),
    ExitCode(37, "DRIVER_UNSUPPORTED", ERROR,
             "the Fast Downward driver does not support a requested feature on this platform (for example "
             "time or memory limits)"),
]
EXIT_CODES = {entry.code: entry for entry in _CODES}


def describe(code: int) -> ExitCode:
    """The status and meaning of an exit code, including negative codes (killed by a signal)."""
    known = EXIT_CODES.get(code)
    if known is not None:
        return known
    # The driver passes a component's death by signal N on as exit status 256 - N (e.g. 232).
    signal_number = -code if code < 0 else 256 - code if 128 < code < 256 else None
    if signal_number is not None:
        try:
            signal_name = signal.Signals(signal_number).name
        except ValueError:
            signal_name = f"signal {signal_number}"
        if signal_name in ("SIGXCPU", "SIGKILL"):
            return ExitCode(
                code,
                signal_name,
                TIMEOUT,
                f"a planner component was killed by {signal_name}, which is how its CPU time limit "
                "ends it (the limit was too small for the problem, or for starting up at all)",
            )
        return ExitCode(code, signal_name, ERROR, f"a planner component was killed by {signal_name}")
    return ExitCode(code, "UNKNOWN", ERROR, f"Fast Downward exited with the undocumented code {code}")


def exit_meaning(code: int) -> str:
    """One sentence for feedback: `Fast Downward exit code 11 (SEARCH_UNSOLVABLE): ...`."""
    entry = describe(code)
    return f"Fast Downward exit code {code} ({entry.name}): {entry.meaning}"
