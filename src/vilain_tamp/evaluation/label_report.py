"""report.md's section on success per feasibility label (rows from evaluation/label_summary.py)."""

from __future__ import annotations

from vilain_tamp.evaluation.label_summary import LabelRow
from vilain_tamp.evaluation.labels import cp_label, method_label

LABEL_NAMES = {"feasible": "feasible", "needs_correction": "needs correction", "infeasible": "infeasible"}


def label_section(rows: list[LabelRow], several_models: bool = False) -> list[str]:
    """A table of correct answers per label and setting (empty when no line carried a label)."""
    if not rows:
        return []
    out = ["## Success per feasibility label", "",
           "Each problem's label says what planning its ground truth found: feasible, needs correction (the "
           "ground truth, or the ground truth without its CanNotReach facts, fails first at the motion level, as "
           "a model's problem would) or infeasible (no verified plan exists). *Correct* is a success for the "
           "first two and, for an infeasible problem, an episode that ends reporting no verified plan; a plan "
           "handed back for an infeasible problem is a *false plan*. %SR is the paper's success rate, where an "
           "infeasible problem always counts as a failure. A generated set stores the label its generator found; "
           "the packaged benchmark derives it from its infeasible and needs-correction fields, so there "
           "*needs correction* means the ground truth itself failed first (its CanNotReach facts included).", "",
           "| Setting | Label | n | correct % | %SR | false plans | errors |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        setting = f"{method_label(r.method, r.interpreter, r.icl, False, r.model if several_models else '')}, " \
                  f"{cp_label(r.max_cp)}"
        out.append(f"| {setting} | {LABEL_NAMES.get(r.label, r.label)} | {r.n} | {100 * r.correct_rate:.1f} | "
                   f"{100 * r.success_rate:.1f} | {r.false_plans} | {r.errors} |")
    return out + [""]
