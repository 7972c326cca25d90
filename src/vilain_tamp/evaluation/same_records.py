"""Whether two sweeps recorded the same episodes: every field compared but the measured times.

What guards the promise that where and how episodes run changes nothing (the local pool, Ray's
warm actors, fresh Ray workers; one worker or many): the results lines, each episode's record and
its verified trajectories must be equal, apart from wall-clock durations, which differ between
any two runs. The records hold no process ids or host names to mask.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from vilain_tamp.evaluation.results_file import RESULTS_NAME

#: the record fields that are measured durations (contract/stats.py's Times, the attempts' and
#: replays' times, model latency): the only fields two runs of one episode may differ in
MEASURED = frozenset({"time", "time_s", "total_s", "model_s", "task_planning_s", "motion_planning_s", "replay_s",
                      "latency_s", "wall_s", "wall_time_s"})


def without_times(data: Any) -> Any:
    """`data` (parsed JSON) with every MEASURED field removed, at any depth."""
    if isinstance(data, dict):
        return {key: without_times(value) for key, value in data.items() if key not in MEASURED}
    if isinstance(data, list):
        return [without_times(value) for value in data]
    return data


def first_difference(first: Any, second: Any, where: str = "") -> str | None:
    """The path of the first place two parsed JSON values differ (None when they are equal)."""
    if isinstance(first, dict) and isinstance(second, dict):
        for key in sorted(set(first) | set(second)):
            if key not in first or key not in second:
                return f"{where}.{key} (only in {'the first' if key in first else 'the second'})"
            found = first_difference(first[key], second[key], f"{where}.{key}")
            if found is not None:
                return found
        return None
    if isinstance(first, list) and isinstance(second, list):
        if len(first) != len(second):
            return f"{where or 'the list'} ({len(first)} items against {len(second)})"
        for index, (a, b) in enumerate(zip(first, second)):
            found = first_difference(a, b, f"{where}[{index}]")
            if found is not None:
                return found
        return None
    return None if first == second else f"{where or 'the value'}: {first!r} against {second!r}"


def _lines(directory: Path) -> dict[str, Any]:
    lines = [json.loads(text) for text in (directory / RESULTS_NAME).read_text(encoding="utf-8").splitlines() if text]
    return {line["episode"]: without_times(line) for line in lines}


def record_differences(first: Path, second: Path) -> list[str]:
    """Where the sweeps in `first` and `second` differ, one line each (empty: the same records).

    Compared: the results lines (matched by episode, in any order), each episode's record, and the
    files written beside the records (trajectories, executions), all without their measured times."""
    differences: list[str] = []
    lines_a, lines_b = _lines(first), _lines(second)
    for episode in sorted(set(lines_a) ^ set(lines_b)):
        differences.append(f"{episode}: recorded in only one sweep")
    for episode in sorted(set(lines_a) & set(lines_b)):
        found = first_difference(lines_a[episode], lines_b[episode])
        if found is not None:
            differences.append(f"{RESULTS_NAME} line of {episode}: {found}")
    names_a = {path.relative_to(first).as_posix() for path in (first / "episodes").glob("*.json")}
    names_b = {path.relative_to(second).as_posix() for path in (second / "episodes").glob("*.json")}
    for name in sorted(names_a ^ names_b):
        differences.append(f"{name}: written in only one sweep")
    for name in sorted(names_a & names_b):
        a = without_times(json.loads((first / name).read_text(encoding="utf-8")))
        b = without_times(json.loads((second / name).read_text(encoding="utf-8")))
        found = first_difference(a, b)
        if found is not None:
            differences.append(f"{name}: {found}")
    return differences
