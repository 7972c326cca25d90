"""The report's execution section: a figure of execution success against disturbance size,
adaptive against open-loop execution, and the table of every execution row.

Drawn, like the other figures, with matplotlib's object API on the Agg canvas, from the summary's
execution rows alone, so `--report-only` rebuilds it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from vilain_tamp.evaluation.execution_summary import OVERALL, ExecutionRow
from vilain_tamp.evaluation.labels import cp_label, method_label, percent, task_label

FIGURE = "execution_vs_disturbance.png"
MODE_STYLES: dict[str, dict[str, Any]] = {"adaptive": dict(linestyle="-", marker="o"), "open-loop": dict(linestyle="--", marker="s")}
KIND_LABELS = {"slice_shift": "slice displacement (m)", "pose_noise": "start pose noise SD (m)",
               "obs_noise": "depth noise SD (m)", "grasp_slip": "grasp slip probability",
               "move": "object moved between actions (m)"}


def _setting(row: ExecutionRow, show: bool) -> str:
    text = f"{method_label(row.method, row.interpreter, row.icl, False)}, {cp_label(row.max_cp)}"
    return text if show else ""


def _kind(rows: list[ExecutionRow]) -> str | None:
    return next((r.kind for r in rows if r.kind and r.size > 0), next((r.kind for r in rows if r.kind), None))


def draw_execution(rows: list[ExecutionRow], path: Path) -> Path:
    """One panel per task and one for all tasks: success of executed plans against the size."""
    tasks = list(dict.fromkeys(r.task for r in rows if r.task != OVERALL)) + [OVERALL]
    settings = sorted({(r.method, r.interpreter, r.max_cp, r.icl) for r in rows})
    columns = min(3, len(tasks))
    lines = (len(tasks) + columns - 1) // columns
    figure = Figure(figsize=(4.2 * columns + 1.5, 3.2 * lines))
    kind = _kind(rows)
    for index, task in enumerate(tasks):
        axes = figure.add_subplot(lines, columns, index + 1)
        for setting in settings:
            for mode, style in MODE_STYLES.items():
                mine = sorted((r for r in rows if r.task == task and r.mode == mode
                               and (r.method, r.interpreter, r.max_cp, r.icl) == setting and r.executed),
                              key=lambda r: r.size)
                if not mine:
                    continue
                label = mode + (f", {cp_label(setting[2])}" if len(settings) > 1 else "")
                axes.plot([r.size for r in mine], [100 * r.success_rate for r in mine], label=label, **style)
        axes.set_ylim(-5, 105)
        axes.set_title(f"{task_label(task)}", fontsize=9)
        axes.set_xlabel(KIND_LABELS.get(kind or "", kind or "disturbance size"), fontsize=8)
        axes.set_ylabel("execution success (%)", fontsize=8)
        axes.grid(alpha=0.3)
        if index == len(tasks) - 1:
            axes.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    figure.suptitle("Execution in physics of verified plans: adaptive vs open-loop", fontsize=10)
    figure.tight_layout()
    FigureCanvasAgg(figure)
    figure.savefig(path, dpi=120, bbox_inches="tight")
    return path


def _paragraph(rows: list[ExecutionRow]) -> str:
    overall = [r for r in rows if r.task == OVERALL]
    show = len({(r.method, r.interpreter, r.max_cp, r.icl) for r in overall}) > 1
    parts = []
    for r in overall:
        if r.mode != "adaptive":
            continue
        other = next((o for o in overall if o.mode == "open-loop" and o.disturb == r.disturb
                      and (o.method, o.interpreter, o.max_cp, o.icl) == (r.method, r.interpreter, r.max_cp, r.icl)), None)
        where = ", ".join(p for p in (_setting(r, show), f"disturbance {r.disturb}") if p)
        text = f"{where}: adaptive {percent(r.success_rate)}% of {r.executed} executions"
        if other is not None:
            text += (f", open-loop {percent(other.success_rate)}%; open-loop failed {r.open_loop_failures} times and "
                     f"adaptive execution recovered {r.recovered} of them ({r.replans_mean:.2f} replans per adaptive "
                     "execution)")
        parts.append(text)
    return ("Each verified plan is executed in MuJoCo physics from its stored trajectories (UR5e arms under joint "
            "position control, grasps by contact, the slicing skill as a black box), observed through the scene "
            "camera before each action and after each skill, once per mode: adaptive execution replans the rest of "
            "an (A) group of trackable motions from the observed state when objects deviate, open-loop execution "
            "runs the plan as verified (the paper's Section V-D). Success means every goal literal holds on the "
            "physical end state and no execution failure (a contradicted effect, a failed replan, a missed skill "
            "end pose) stopped the plan. The two modes of an episode share its seed, so they meet the same "
            "disturbance draws. Rates in the figure are over executed (verified) plans. Pooled: "
            + ("; ".join(parts) if parts else "no adaptive executions") + ".")


def execution_section(rows: list[ExecutionRow], figure: Path | None) -> list[str]:
    """The markdown lines of the section (nothing for a sweep without --execute)."""
    if not rows:
        return []
    out = ["## Execution in physics", ""]
    if figure is not None:
        out += [f"![execution success against disturbance size]({figure.name})", ""]
    out += [_paragraph(rows), "",
            "Executed: verified plans executed of the row's trials; %SR over executed plans, %SR all over every "
            "trial (a plan not found counts as a failed execution); replans per execution and the failed ones; "
            "simulated and wall seconds per execution; failed executions by their first failure.", "",
            "| Task | Setting | Mode | Disturbance | Executed | %SR | %SR all | Recovered | Replans | Failed replans "
            "| Sim s | Wall s | Failures |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        recovered = f"{r.recovered}/{r.open_loop_failures}" if r.open_loop_failures is not None else "–"
        failures = ", ".join(f"{k} ×{n}" for k, n in r.failure_reasons.items()) or "–"
        out.append(f"| {task_label(r.task)} | {method_label(r.method, r.interpreter, r.icl, False)}, "
                   f"{cp_label(r.max_cp)} | {r.mode} | {r.disturb} | {r.executed}/{r.n} | {percent(r.success_rate)} | "
                   f"{percent(r.success_rate_all)} | {recovered} | {r.replans_mean:.2f} | {r.replans_failed} | "
                   f"{r.sim_time_mean_s:.1f} | {r.wall_time_mean_s:.1f} | {failures} |")
    return out + ["", "Recovered: of the executed episodes where open-loop execution failed under the same "
                  "disturbance, those adaptive execution completed.", ""]


__all__ = ["FIGURE", "draw_execution", "execution_section"]
