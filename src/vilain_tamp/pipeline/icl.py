"""Where a model method's in-context examples come from: the same task, the other tasks, or one named task.

Why a choice: an example from the same task shows the model nearly the answer (the same objects,
the same kind of goal), while the authors' run grid also takes it from another task; the two
measure different things, so the record's settings say which (`MethodSettings.icl_source`). The
examples are read from the benchmark the episode's problem belongs to (an imported one too), never
include the problem itself, and are chosen in benchmark order, so a rerun shows the same ones.
"""

from __future__ import annotations

from typing import Any

from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import Domain

__all__ = ["ICL_SOURCES", "check_icl_source", "icl_pairs", "icl_problems"]

#: the named sources; any benchmark task's name is a source too
ICL_SOURCES = ("same", "other")


def check_icl_source(source: str) -> None:
    """`InputError` unless `source` is same, other or a task's name."""
    from vilain_tamp.benchmark.dataset import ALL_TASKS

    if source not in ICL_SOURCES and source not in ALL_TASKS:
        raise InputError(f"unknown in-context example source '{source}' (same, other, or a task: "
                         f"{', '.join(ALL_TASKS)})", argument="icl_source")


def icl_pairs(task: str | None, problem_id: int | None, n: int, domain: Domain, source: str = "same",
              benchmark: str | None = None) -> list[tuple[str, str, list[Any]]]:
    """N in-context examples (instruction, ground-truth problem text, its plan) from `source`, never
    the episode's own problem; fewer when the source has fewer problems."""
    from vilain_tamp.symbolic.planner import plan

    out = []
    for other in icl_problems(task, problem_id, n, source, benchmark):
        text = other.problem_path.read_text(encoding="utf-8")
        out.append((other.instruction, text, plan(domain, text).steps))
    return out


def icl_problems(task: str | None, problem_id: int | None, n: int, source: str = "same",
                 benchmark: str | None = None) -> list[Any]:
    """The benchmark problems (`BenchmarkProblem`) `icl_pairs` shows, in order: what a record names."""
    if n <= 0 or task is None:
        return []
    check_icl_source(source)
    from vilain_tamp.benchmark.dataset import ALL_TASKS, list_problems, tasks_in

    if source == "other":  # round robin over the other tasks, in benchmark order: task by task, lowest numbers first
        others = [t for t in tasks_in(benchmark) if t != task and t in ALL_TASKS]
        per_task = [list_problems(t, benchmark) for t in others]
        candidates = [problems[i] for i in range(max(map(len, per_task), default=0))
                      for problems in per_task if i < len(problems)]
    else:
        chosen_task = task if source == "same" else source
        if chosen_task not in tasks_in(benchmark):
            raise InputError(f"no problems of task '{chosen_task}' to take in-context examples from", argument="icl_source")
        candidates = list_problems(chosen_task, benchmark)
    return [p for p in candidates if (p.task, p.number) != (task, problem_id)][:n]
