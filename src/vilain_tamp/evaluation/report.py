"""report.md: the sweep's figures and tables, each with a note on how to read it next to the paper.

Everything here is computed from the summary, which is computed from results.jsonl alone, so
`vilain-tamp eval --report-only` can rebuild the report at any time (after a resume, say).
"""

from __future__ import annotations

import json
from pathlib import Path

from vilain_tamp.evaluation.execution_report import execution_section
from vilain_tamp.evaluation.label_report import label_section
from vilain_tamp.evaluation.labels import MODE_LABELS, cp_label, method_label, percent, task_label
from vilain_tamp.evaluation.model_report import model_study_section, usage_section
from vilain_tamp.evaluation.plots import combo_label, combo_of, combos, draw_all
from vilain_tamp.evaluation.reading_report import reading_section
from vilain_tamp.evaluation.repairs import RepairRow
from vilain_tamp.evaluation.summary import OVERALL, Summary, SummaryRow
from vilain_tamp.pipeline.failure_modes import FAILURE_MODES

REPORT_NAME = "report.md"

# The paper's Table 1 (ViLaIn-TAMP-CP with GPT-4o): %SR without ICL and with one ICL example.
PAPER_TABLE1_SR = {
    "pick_and_place": (92.0, 92.0),
    "pick_obstacle_dual": (84.4, 89.0),
    "pick_obstacle_single": (40.0, 49.0),
    "slice_food": (90.0, 98.0),
    "slice_and_serve": (80.0, 86.0),
}


#: Said wherever the rules interpreter's numbers stand next to the paper's model rows.
RULES_NOTE = (
    "Note on the rules interpreter: it reads the scene's true state (an oracle for perception: no detection, no "
    "initial-state estimation); it only parses the instruction and learns from the feedback. Its numbers measure "
    "the instruction parsing, TAMP and corrective planning, not a vision-language model; the paper's rows are "
    "GPT-4o writing the whole problem from the image."
)


def _label(summary: Summary, row: SummaryRow) -> str:
    """The row's method, interpreter, ICL and (in a study of several models) model."""
    return combo_label(summary, combo_of(row))


def _order(row: SummaryRow) -> tuple:
    return (row.method, row.interpreter, row.icl, row.model, row.max_cp)


def _success_paragraph(summary: Summary) -> str:
    parts = []
    for combo in combos(summary):
        rates = sorted((r.max_cp, r.success_rate) for r in summary.overall_rows() if combo_of(r) == combo)
        text = ", ".join(f"{percent(rate)}% with {cp_label(cp)}" for cp, rate in rates)
        parts.append(f"{combo_label(summary, combo)}: {text}")
    return (
        "Read it like the paper's main-results figure (Fig. \"Comparison of ViLaIn-TAMP and the baseline\"): "
        "one group of bars per task, hatched bars without corrective planning (N_CP,max = 0), solid bars "
        "with the largest N_CP,max of the sweep. In the paper (GPT-4o, N_CP,max = 3) ViLaIn-TAMP-CP is best on "
        "every task, the baseline trails by 17.5 points on average, and CP lifts both by a large margin. "
        "A trial succeeds when a complete, collision-free plan is found and it reaches the ground-truth goal "
        "from the ground-truth initial state. Pooled over the tasks here: " + "; ".join(parts) + "."
    )


def _failure_paragraph(summary: Summary) -> str:
    parts = []
    for row in sorted(summary.overall_rows(), key=_order):
        worst = max(FAILURE_MODES, key=lambda mode: row.failure_modes[mode])
        total = sum(row.failure_modes.values())
        name = f"{_label(summary, row)}, {cp_label(row.max_cp)}"
        if total == 0:
            parts.append(f"{name}: no failures")
        else:
            parts.append(f"{name}: {percent(total)}% of trials fail, most often {MODE_LABELS[worst]} "
                         f"({percent(row.failure_modes[worst])}%)")
    return (
        "As in the paper's failure-modes figure, each failed trial is counted once, under the mode of its last "
        "attempt, and the bars are rates over all trials (a bar's height is 100% minus the success rate). "
        "The paper finds mode (4), a valid plan for the wrong goal, mostly in the baseline and never in "
        "ViLaIn-TAMP, whose symbolic planner plans for the stated goal; mode (1) comes from misdetected objects "
        "and mode (3) from incomplete or contradictory predicates. Here: " + "; ".join(parts) + "."
    )


def _unavailable_paragraph(summary: Summary) -> list[str]:
    """How many episodes the model endpoint could not serve (none: nothing is said)."""
    rows = [r for r in sorted(summary.overall_rows(), key=_order) if r.model_unavailable]
    total = sum(r.model_unavailable for r in rows)
    if not total:
        return []
    per = "; ".join(f"{_label(summary, r)}, {cp_label(r.max_cp)}: {r.model_unavailable}"
                    for r in rows)
    return [
        f"{total} episode{'s' if total != 1 else ''} ended `model_unavailable`: the model endpoint could not serve "
        "them (unreachable, rate limits, errors or time-outs after the retries, or the episode's model time used "
        "up). That is not a failure of the method and not one of the paper's four modes, so they are left out of "
        "the rates, figures and planning tables of this report (n counts the trials evaluated; the model usage "
        f"table still counts their calls); rerun the sweep into a new --out when the endpoint is back (--resume keeps "
        f"them as they are). Per setting: {per}.",
        "",
    ]


def _cp_paragraph(summary: Summary) -> str:
    parts = []
    for combo in combos(summary):
        rates = sorted((r.max_cp, r.success_rate) for r in summary.overall_rows() if combo_of(r) == combo)
        parts.append(f"{combo_label(summary, combo)}: "
                     + " → ".join(f"{percent(rate)}% (N={cp})" for cp, rate in rates))
    return (
        "The paper's corrective-planning figure plots success against N_CP,max ∈ {0, 1, 3}: ViLaIn-TAMP-No-CP "
        "averages 45% and every extra round of feedback-driven revision helps. Each line here is a task, the "
        "dashed line pools every trial. Pooled: " + "; ".join(parts) + "."
    )


def _metrics_table(summary: Summary, method: str, interpreter: str, max_cp: int, model: str) -> list[str]:
    mine = [r for r in summary.rows
            if (r.method, r.interpreter, r.max_cp, r.model) == (method, interpreter, max_cp, model)]
    icls = sorted({r.icl for r in mine})
    rows = {(r.task, r.icl): r for r in mine}
    tasks = [t for t in dict.fromkeys(r.task for r in summary.rows) if any((t, i) in rows for i in icls)]
    names = ("%SR", "#TP", "#MP", "Mean s", "SD s", "n")
    head = ["Task"] + [f"{name} (ICL={icl})" if len(icls) > 1 else name for icl in icls for name in names]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for task in tasks:
        cells = [task_label(task)]
        for icl in icls:
            row = rows.get((task, icl))
            cells += ([percent(row.success_rate), f"{row.tp_mean:.2f}", f"{row.mp_mean:.2f}", f"{row.time_mean_s:.2f}",
                       f"{row.time_sd_s:.2f}", str(row.n)] if row else ["–"] * 6)
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _table_section(summary: Summary) -> list[str]:
    paper = summary.protocol == "paper"  # only then are #TP and #MP the paper's quantities
    out = [
        "## Planning metrics (the paper's Table 1)", "",
        "%SR success rate, #TP mean task-planning attempts (Fast Downward calls), #MP mean motion-planning "
        "attempts (skeletons sent to the motion level), Mean/SD the planning time of a trial in seconds (the "
        "whole episode: interpretation, model calls, task and motion planning; SD over trials, n − 1). "
        + ("The paper's Table 1 is ViLaIn-TAMP-CP with GPT-4o; compare its columns with the largest N_CP,max below. "
           if paper else "")
        + "Times are not comparable across machines, and ours include no model latency for the rules interpreter.",
        "",
    ]
    several = len(summary.models()) > 1  # a model study: one table per model, or one model's would overwrite another's
    settings = sorted({(r.method, r.interpreter, r.max_cp, r.model) for r in summary.rows})
    for method, interpreter, max_cp, model in settings:
        out += [f"### {method_label(method, interpreter, 0, False, model if several else '')}, {cp_label(max_cp)}", ""]
        out += _metrics_table(summary, method, interpreter, max_cp, model) + [""]
    if not paper:
        return out + [f"The paper's Table 1 is not shown beside these numbers: this sweep ran the {summary.protocol} "
                      "protocol, which re-asks unusable answers inside a stage (not counted in #TP) and stops "
                      "corrective planning early. Run the sweep with `--protocol paper` to compare with it.", ""]
    out += ["Paper, Table 1 (GPT-4o, ViLaIn-TAMP-CP), %SR:", "",
            "| Task | without ICL | ICL = 1 |", "|---|---|---|"]
    for task, (without, with_icl) in PAPER_TABLE1_SR.items():
        out.append(f"| {task_label(task)} | {without:.1f} | {with_icl:.1f} |")
    return out + [""]


def _quality_section(summary: Summary) -> list[str]:
    rows = [r for r in summary.rows if r.problem_quality]
    if not rows:
        return []
    out = ["## Problem quality against the ground truth", "",
           "Mean F1 of the final problem's objects, initial facts and goal against the ground-truth problem "
           "(episodes whose final problem parsed), and how often the plan found also solves the ground truth.", "",
           "| Task | Setting | n | objects F1 | init F1 | goal F1 | exact | plan solves GT |",
           "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        q = r.problem_quality or {}
        f1 = [f"{q[k]:.3f}" if isinstance(q.get(k), float) else "–" for k in ("objects_f1", "init_f1", "goal_f1")]
        setting = f"{_label(summary, r)}, {cp_label(r.max_cp)}"
        out.append(f"| {task_label(r.task)} | {setting} | {q.get('n')} | " + " | ".join(f1)
                   + f" | {percent(q.get('exact_rate', 0.0))}% | "
                   f"{percent(q.get('plan_solves_ground_truth_rate', 0.0))}% |")
    return out + [""]


def render_report(summary: Summary, figures: dict[str, Path], benchmark: str | Path | None = None,
                  poses: dict | None = None) -> str:
    """The markdown text; figures are linked by file name (they sit beside report.md). `poses`: the
    sweep's DIR/poses.json, when it planned on perceived poses."""
    tasks = [task_label(r.task) for r in summary.rows if r.task != OVERALL]
    out = ["# ViLaIn-TAMP evaluation", "",
           f"{summary.episodes} episodes over {len(dict.fromkeys(tasks))} tasks, "
           f"{len({r.setting() for r in summary.rows})} settings (method, interpreter, N_CP,max, ICL). "
           "Rebuild with `vilain-tamp eval --out DIR --report-only`; numbers are in summary.json.", ""]
    out += _environment_paragraph(summary)
    out += [_protocol_paragraph(summary.protocol), ""]
    if any(r.interpreter == "rules" for r in summary.rows):
        out += [RULES_NOTE, ""]
    if poses and poses.get("poses") == "perceived":
        out += [f"Planned on perceived poses: object positions estimated from the boxes and the rendered depth, "
                f"boxes shifted by noise {poses.get('box_noise', 0.0):g} (normalised image units); success is "
                "judged on the perceived scene.", ""]
    if summary.skipped_lines:
        out += [f"Skipped unreadable lines of results.jsonl: {', '.join(map(str, summary.skipped_lines))}.", ""]
    if not summary.rows:
        return "\n".join(out + ["No episodes yet.", ""])
    out += ["## Success rate per task", "", f"![success rate per task]({figures['success'].name})", "",
            _success_paragraph(summary), "",
            "## Failure modes", "", f"![failure modes]({figures['failure_modes'].name})", "",
            _failure_paragraph(summary), ""]
    out += _unavailable_paragraph(summary)
    out += ["## Effect of corrective planning", "", f"![success against N_CP,max]({figures['cp'].name})", "",
            _cp_paragraph(summary), ""]
    out += (repairs_section(summary.repairs) + model_study_section(summary) + _table_section(summary)
            + label_section(summary.labels, len(summary.models()) > 1) + reading_section(summary)
            + _kinds_section(summary, benchmark)
            + _quality_section(summary) + usage_section(summary) + execution_section(summary.execution, figures.get("execution")))
    return "\n".join(out)


def _protocol_paragraph(protocol: str) -> str:
    """Which corrective-planning protocol the numbers come from (summary.json's "protocol")."""
    from vilain_tamp.pipeline.protocol import PROTOCOLS

    known = PROTOCOLS.get(protocol)
    if known is None:
        return f"Protocols: {protocol} (episodes of several protocols pooled: the numbers mix two loops)."
    return f"Protocol: {protocol} ({known.description})."


def _environment_paragraph(summary: Summary) -> list[str]:
    """Where the episodes ran (summary.json's "environments"); several only after an allowed resume."""
    described = [e.describe() if e is not None else "unknown (episodes recorded before sweeps kept their environment)"
                 for e in summary.environments]
    if not described:
        return []
    if len(described) == 1:
        return [f"Environment: {described[0]}.", ""]
    listed = "; ".join(f"({i}) {text}" for i, text in enumerate(described, 1))
    return [f"Environments: the sweep was resumed in another environment, so its episodes ran in {len(described)}, "
            f"and the numbers below pool them: {listed}.", ""]


def _kinds_section(summary: Summary, benchmark: str | Path | None = None) -> list[str]:
    """Failed trials per failure kind of their last attempt, and the problems posed as infeasible."""
    rows = [r for r in summary.rows if r.task != OVERALL and r.failure_kinds]
    out = ["## Failure kinds", "",
           "Failed trials by the failure kind of their last attempt (the motion level's `state_mismatch`, "
           "`does_not_fit`, `collision`, `no_ik`, ...; the task planner's `unsolvable`, ...).", ""]
    if rows:
        out += ["| Task | Setting | Failure kinds |", "|---|---|---|"]
        for r in rows:
            kinds = ", ".join(f"{kind} ×{n}" for kind, n in r.failure_kinds.items())
            model = r.model if len(summary.models()) > 1 else ""
            out.append(f"| {task_label(r.task)} | {method_label(r.method, r.interpreter, r.icl, False, model)}, "
                       f"{cp_label(r.max_cp)} | {kinds} |")
    else:
        out.append("No trial failed.")
    from vilain_tamp.benchmark.dataset import list_problems  # the labels of the benchmark swept

    tasks = {r.task for r in summary.rows}
    infeasible = [p for p in list_problems(root=benchmark) if p.task in tasks and p.infeasible]
    if infeasible:
        out += ["", "Problems posed as instructed that the geometry makes infeasible (they stay in the benchmark "
                "as failing rows; no method can succeed on them):", ""]
        out += [f"- {task_label(p.task)} {p.number}: {p.infeasible}." for p in infeasible]
    return out + [""]


def write_report(summary: Summary, directory: Path, benchmark: str | Path | None = None) -> Path:
    """Draw the figures and write report.md into `directory` (`benchmark`: the directory swept)."""
    figures = draw_all(summary, directory)
    path = directory / REPORT_NAME
    poses = None
    if (directory / "poses.json").is_file():
        try:
            poses = json.loads((directory / "poses.json").read_text(encoding="utf-8"))
        except (OSError, ValueError):
            poses = None
    path.write_text(render_report(summary, figures, benchmark, poses), encoding="utf-8")
    return path


__all__ = ["REPORT_NAME", "render_report", "write_report"]


def repairs_section(rows: list[RepairRow]) -> list[str]:
    """A table of starts and repairs per task and setting (nothing without recorded-failure starts)."""
    if not rows:
        return []
    out = ["## Recorded failures repaired by corrective planning", "",
           "Each episode started Algorithm 1 from one recorded wrong interpretation of a problem (the authors' "
           "failure_problems/, kept as the problem's recorded_failures/) instead of the interpreter's own problem; "
           "it is repaired when a verified plan reaching the ground-truth goal is found within N_CP,max revisions.",
           "", "| Task | Setting | problems | starts | repaired |", "|---|---|---|---|---|"]
    for row in rows:
        task = "all tasks" if row.task == OVERALL else task_label(row.task)
        setting = f"{method_label(row.method, row.interpreter, row.icl, row.icl > 0, row.model)}, {cp_label(row.max_cp)}"
        out.append(f"| {task} | {setting} | {row.problems} | {row.starts} | {row.repaired} of {row.starts} |")
    return out + [""]
