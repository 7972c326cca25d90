"""The report's figures as PNG files, drawn like the paper's Section V figures.

Figures are built with matplotlib's object API on the Agg canvas (no pyplot, no display, no
global backend state), so drawing them in a process that also renders with MuJoCo is safe.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from vilain_tamp.evaluation.labels import MODE_LABELS, cp_label, method_label, task_label
from vilain_tamp.evaluation.summary import OVERALL, Summary, SummaryRow
from vilain_tamp.pipeline.failure_modes import FAILURE_MODES

MODE_COLOURS = {"nonexistent_object": "#8c6bb1", "manipulation_planning": "#e6550d",
                "task_planning": "#3182bd", "wrong_goal": "#31a354"}

FIGURES = {
    "success": "success_by_task.png",
    "failure_modes": "failure_modes.png",
    "cp": "success_vs_cp.png",
}

Combo = tuple[str, str, int, str]  # method, interpreter, icl, model ("" without one)


def combo_of(row: SummaryRow) -> Combo:
    """A row's series: its setting but N_CP,max, and its model, so a model study's models never overwrite each other."""
    return (row.method, row.interpreter, row.icl, row.model)


def combos(summary: Summary) -> list[Combo]:
    return sorted({combo_of(r) for r in summary.rows})


def combo_label(summary: Summary, combo: Combo) -> str:
    """The series' name; the model is named only when the sweep has several (one-model reports stay as they were)."""
    method, interpreter, icl, model = combo
    show_icl = len({r.icl for r in summary.rows}) > 1
    return method_label(method, interpreter, icl, show_icl, model if len(summary.models()) > 1 else "")




def _tasks(summary: Summary) -> list[str]:
    seen: list[str] = []
    for row in summary.rows:
        if row.task not in seen:
            seen.append(row.task)
    return seen  # task rows come first in benchmark order, then "overall"


def _lookup(summary: Summary) -> dict[tuple, SummaryRow]:
    """(task, N_CP,max, combo) -> row."""
    return {(r.task, r.max_cp, combo_of(r)): r for r in summary.rows}


def _save(figure: Figure, path: Path) -> Path:
    FigureCanvasAgg(figure)
    figure.savefig(path, dpi=120, bbox_inches="tight")
    return path


def success_by_task(summary: Summary, path: Path) -> Path:
    """Grouped bars: per task, each method without CP (N=0) and with its largest N_CP,max."""
    rows = _lookup(summary)
    tasks = _tasks(summary)
    series: list[tuple[Combo, int]] = []
    for combo in combos(summary):
        cps = sorted({r.max_cp for r in summary.rows if combo_of(r) == combo})
        chosen = ([0] if 0 in cps else []) + ([cps[-1]] if cps[-1] > 0 else [])
        series.extend((combo, cp) for cp in chosen)
    figure = Figure(figsize=(max(7.0, 1.6 * len(tasks) + 0.4 * len(series)), 4.2))
    axes = figure.add_subplot()
    width = 0.8 / max(1, len(series))
    for i, (combo, cp) in enumerate(series):
        xs, ys = [], []
        for t, task in enumerate(tasks):
            row = rows.get((task, cp, combo))
            if row is not None:
                xs.append(t - 0.4 + width * (i + 0.5))
                ys.append(100 * row.success_rate)
        bars = axes.bar(xs, ys, width, label=f"{combo_label(summary, combo)} {cp_label(cp)}",
                        hatch="//" if cp == 0 else None, edgecolor="white")
        axes.bar_label(bars, fmt="%.0f", fontsize=7, padding=1)
    axes.set_xticks(range(len(tasks)), [task_label(t) for t in tasks], fontsize=8)
    axes.set_ylabel("success rate (%)")
    axes.set_ylim(0, 110)
    axes.set_title("Success rate per task, with and without corrective planning")
    axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    figure.tight_layout()
    return _save(figure, path)


def failure_modes(summary: Summary, path: Path) -> Path:
    """Stacked bars of the four failure modes as rates over all trials, per task and N_CP,max."""
    rows = _lookup(summary)
    tasks = _tasks(summary)
    groups = combos(summary)
    figure = Figure(figsize=(max(7.0, 2.0 * len(tasks)), 2.8 * len(groups) + 0.8))
    top = 0.0
    for g, combo in enumerate(groups):
        axes = figure.add_subplot(len(groups), 1, g + 1)
        cps = sorted({r.max_cp for r in summary.rows if combo_of(r) == combo})
        width = 0.8 / len(cps)
        for t, task in enumerate(tasks):
            for i, cp in enumerate(cps):
                row = rows.get((task, cp, combo))
                if row is None:
                    continue
                x = t - 0.4 + width * (i + 0.5)
                bottom = 0.0
                for mode in FAILURE_MODES:
                    value = 100 * row.failure_modes[mode]
                    axes.bar(x, value, width * 0.9, bottom=bottom, color=MODE_COLOURS[mode],
                             label=MODE_LABELS[mode] if (t == 0 and i == 0) else None)
                    bottom += value
                top = max(top, bottom)
                axes.text(x, bottom + 1, f"N={cp}", ha="center", va="bottom", fontsize=6)
        axes.set_xticks(range(len(tasks)), [task_label(t) for t in tasks], fontsize=8)
        axes.set_ylabel("rate over all trials (%)", fontsize=8)
        axes.set_title(combo_label(summary, combo), fontsize=9)
        axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    for axes in figure.axes:
        axes.set_ylim(0, max(10.0, top * 1.1 + 5))
    figure.tight_layout()
    return _save(figure, path)


def success_vs_cp(summary: Summary, path: Path) -> Path:
    """Lines of success rate against N_CP,max, one per task, with the pooled rate dashed."""
    groups = combos(summary)
    figure = Figure(figsize=(6.5, 3.6 * len(groups)))
    for g, combo in enumerate(groups):
        axes = figure.add_subplot(len(groups), 1, g + 1)
        mine = [r for r in summary.rows if combo_of(r) == combo]
        for task in _tasks(summary):
            points = sorted((r.max_cp, 100 * r.success_rate) for r in mine if r.task == task)
            if not points:
                continue
            style: dict[str, Any] = dict(color="black", linestyle="--", linewidth=2) if task == OVERALL else {}
            axes.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=task_label(task), **style)
        cps = sorted({r.max_cp for r in mine})
        axes.set_xticks(cps)
        axes.set_xlabel("maximum corrective planning attempts N_CP,max")
        axes.set_ylabel("success rate (%)")
        axes.set_ylim(0, 105)
        axes.set_title(f"Effect of corrective planning: {combo_label(summary, combo)}", fontsize=9)
        axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    figure.tight_layout()
    return _save(figure, path)


def draw_all(summary: Summary, directory: Path) -> dict[str, Path]:
    """Every figure into `directory`; nothing is drawn for an empty summary."""
    if not summary.rows:
        return {}
    figures = {
        "success": success_by_task(summary, directory / FIGURES["success"]),
        "failure_modes": failure_modes(summary, directory / FIGURES["failure_modes"]),
        "cp": success_vs_cp(summary, directory / FIGURES["cp"]),
    }
    if any(row.executed for row in summary.execution):  # an --execute sweep
        from vilain_tamp.evaluation.execution_report import FIGURE, draw_execution

        figures["execution"] = draw_execution(summary.execution, directory / FIGURE)
    return figures
