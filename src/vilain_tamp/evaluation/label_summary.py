"""Success per feasibility label: how a setting does on feasible, needs-correction and infeasible problems.

A problem's label says what planning its ground truth found (benchmark/dataset.py `LABELS`); a
generated set stores it, the packaged benchmark derives it from its infeasible and
needs-correction fields. The paper's success rate counts an infeasible problem as a failure
whatever the system does; here it is judged on what a user needs from it: an infeasible problem
is answered correctly when the episode ends reporting that no verified plan exists (no plan, no
error), and wrongly when it hands back a plan (`false_plans`). Feasible and needs-correction
problems are answered correctly when the episode succeeds. Any episode without a plan and
without an error counts as reporting infeasibility, whatever reason it gives (an interpreter that
names an object the scene lacks too): the user gets no plan, which is what matters here. Episodes
the model endpoint could not serve are left out, as in the main rows; lines without a label
(older sweeps) are not counted.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any, Iterable

from vilain_tamp.benchmark.dataset import LABELS
from vilain_tamp.evaluation.result_line import ResultLine


@dataclass
class LabelRow:
    """The trials of one label under one setting (and model), pooled over tasks."""

    label: str
    method: str
    interpreter: str
    max_cp: int
    icl: int
    n: int
    correct_rate: float  # success for a feasible problem, a reported infeasibility for an infeasible one
    success_rate: float  # the paper's success (a verified plan that reaches the goal)
    false_plans: int  # infeasible problems answered with a plan (0 for the other labels)
    errors: int  # episodes ended by an input or model error
    model: str = ""

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        if not data["model"]:
            del data["model"]
        return data


def answered_correctly(line: ResultLine) -> bool:
    """Whether the episode gave the right answer for its problem's label (see the module docstring)."""
    if line.label == "infeasible":
        return not line.plan_found and not line.error
    return line.success


def model_unavailable(line: ResultLine) -> bool:
    """Whether the model endpoint, not the method, ended this episode (left out, as in the main rows)."""
    from vilain_tamp.pipeline.failure_modes import MODEL_UNAVAILABLE

    return line.failure_kind == MODEL_UNAVAILABLE


def label_rows(lines: Iterable[ResultLine], digits: int = 6) -> list[LabelRow]:
    """One row per setting, model and label present, settings in key order, labels in LABELS order."""
    groups: dict[tuple, list[ResultLine]] = {}
    for line in sorted(lines, key=lambda ln: ln.key.sort_key()):
        if line.label is None or model_unavailable(line):
            continue
        groups.setdefault((*line.key.setting(), line.key.model, line.label), []).append(line)
    rows = []
    for (method, interpreter, max_cp, icl, model, label), members in groups.items():
        n = len(members)
        rows.append(LabelRow(
            label=label, method=method, interpreter=interpreter, max_cp=max_cp, icl=icl, n=n,
            correct_rate=round(sum(answered_correctly(m) for m in members) / n, digits),
            success_rate=round(sum(m.success for m in members) / n, digits),
            false_plans=sum(1 for m in members if label == "infeasible" and m.plan_found),
            errors=sum(1 for m in members if m.error), model=model))
    rows.sort(key=lambda r: ((r.method, r.interpreter, r.max_cp, r.icl), r.model, LABELS.index(r.label)))
    return rows
