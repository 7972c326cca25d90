"""The report's section on recorded failures repaired by corrective planning (`--from-recorded-failures`)."""

from __future__ import annotations

from typing import Any

from vilain_tamp.evaluation.labels import cp_label, method_label, task_label

__all__ = ["repairs_section"]


def repairs_section(rows: list[dict[str, Any]]) -> list[str]:
    """A table of starts and repairs per task and setting (nothing without recorded-failure starts)."""
    if not rows:
        return []
    out = ["## Recorded failures repaired by corrective planning", "",
           "Each episode started Algorithm 1 from one recorded wrong interpretation of a problem (the authors' "
           "failure_problems/, kept as the problem's recorded_failures/) instead of the interpreter's own problem; "
           "it is repaired when a verified plan reaching the ground-truth goal is found within N_CP,max revisions.",
           "", "| Task | Setting | problems | starts | repaired |", "|---|---|---|---|---|"]
    for row in rows:
        task = "all tasks" if row["task"] == "overall" else task_label(row["task"])
        setting = f"{method_label(row['method'], row['interpreter'], row['icl'], row['icl'] > 0, row.get('model', ''))}, " \
                  f"{cp_label(row['max_cp'])}"
        out.append(f"| {task} | {setting} | {row['problems']} | {row['starts']} | {row['repaired']} of {row['starts']} |")
    return out + [""]
