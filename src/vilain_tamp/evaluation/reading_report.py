"""report.md's section on reading the instruction: right, refused, and misread (a wrong goal accepted).

A refusal asks the person to rephrase; a misread plans for something they did not ask. The two
are different failures of an interpreter and are never pooled: each setting's row gives both,
over every wording and over the paraphrased ones alone (sweeps with several samples read the
problems' paraphrases, evaluation/grid.py).
"""

from __future__ import annotations

from vilain_tamp.evaluation.labels import cp_label, method_label, task_label
from vilain_tamp.evaluation.summary import Summary
from vilain_tamp.pipeline.reading import REFUSED, RIGHT, WRONG

__all__ = ["reading_section"]


def _cells(counts: dict[str, int]) -> list[str]:
    if not counts:
        return ["–", "–", "–", "–"]
    return [str(sum(counts.values())), str(counts.get(RIGHT, 0)), str(counts.get(REFUSED, 0)), str(counts.get(WRONG, 0))]


def reading_section(summary: Summary) -> list[str]:
    """The section's lines (none when no trial says how its instruction was read)."""
    rows = [row for row in summary.rows if row.instruction_reading]
    if not rows:
        return []
    several = len(summary.models()) > 1
    out = ["## Reading the instruction", "",
           "How the interpreter read each trial's instruction against the ground truth: right (its first problem "
           "has the ground truth's goal), refused (it asked for a rephrasing) or misread (it accepted a wrong "
           "goal). Misreads are counted apart from refusals; the last columns count the paraphrased wordings only.",
           "", "| Task | Setting | n | right | refused | misread | paraphrases n | right | refused | misread |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        setting = f"{method_label(row.method, row.interpreter, row.icl, False, row.model if several else '')}, " \
                  f"{cp_label(row.max_cp)}"
        cells = [task_label(row.task), setting] + _cells(row.instruction_reading) + _cells(row.paraphrase_reading)
        out.append("| " + " | ".join(cells) + " |")
    return out + [""]
