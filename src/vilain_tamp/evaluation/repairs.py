"""How many recorded wrong interpretations corrective planning repairs (`eval --from-recorded-failures`).

Each episode of such a sweep starts Algorithm 1 from one of a problem's recorded failures (the
authors' failure_problems/) instead of the interpreter's own problem; it is repaired when a
verified plan reaching the ground-truth goal is found within N_CP,max revisions. One row per task
and setting (method, interpreter, N_CP,max, ICL, model), then one per setting over every task.
Episodes the model endpoint could not serve are left out, as everywhere in the summary.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable

from vilain_tamp.evaluation.keys import task_rank
from vilain_tamp.evaluation.label_summary import model_unavailable
from vilain_tamp.evaluation.result_line import ResultLine

__all__ = ["RepairRow", "repair_rows"]

OVERALL = "overall"


@dataclass(frozen=True)
class RepairRow:
    """One task (or OVERALL) and setting: how many recorded failures were started from, and repaired."""

    task: str
    method: str
    interpreter: str
    max_cp: int
    icl: int
    starts: int
    repaired: int
    problems: int  # distinct problems the starts came from
    model: str = ""  # the model a model-driven setting asked ("" for the rules interpreter)

    def to_dict(self) -> dict[str, Any]:
        """The row of summary.json's `recorded_failure_repairs` (`model` only for a model-driven setting)."""
        data: dict[str, Any] = {"task": self.task, "method": self.method, "interpreter": self.interpreter,
                                "max_cp": self.max_cp, "icl": self.icl, "starts": self.starts,
                                "repaired": self.repaired, "problems": self.problems}
        return {**data, "model": self.model} if self.model else data


def repair_rows(lines: Iterable[ResultLine]) -> list[RepairRow]:
    """Starts and repairs per task and setting, then per setting overall (empty: no line started
    from a recorded failure)."""
    started = [line for line in lines if line.key.start and not model_unavailable(line)]
    groups: dict[tuple[Any, ...], list[ResultLine]] = {}
    for line in started:
        setting = (line.key.method, line.key.interpreter, line.key.max_cp, line.key.icl, line.key.model)
        groups.setdefault((line.key.task, *setting), []).append(line)
        groups.setdefault((OVERALL, *setting), []).append(line)
    rows = [RepairRow(task, method, interpreter, max_cp, icl, starts=len(members),
                      repaired=sum(1 for line in members if line.success),
                      problems=len({(line.key.task, line.key.problem) for line in members}), model=model or "")
            for (task, method, interpreter, max_cp, icl, model), members in groups.items()]
    return sorted(rows, key=lambda r: (r.task == OVERALL, task_rank(r.task), r.task, r.method, r.interpreter, r.model,
                                       r.max_cp, r.icl))
