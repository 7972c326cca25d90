"""The report's model-study table and its model-usage table (tokens, and cost with a price table).

Kept apart from report.py so the paper's figures and tables stay readable there; both tables are
computed from the summary alone, like the rest of the report.
"""

from __future__ import annotations

from vilain_tamp.evaluation.labels import cp_label, method_label, percent, task_label
from vilain_tamp.evaluation.summary import OVERALL, Summary, SummaryRow


def _setting_label(row: SummaryRow, show_icl: bool) -> str:
    return f"{method_label(row.method, row.interpreter, row.icl, show_icl)}, {cp_label(row.max_cp)}"


def model_study_section(summary: Summary) -> list[str]:
    """Success per task and model, one column per method, N_CP,max and ICL (only for model sweeps)."""
    models = summary.models()
    if not models:
        return []
    show_icl = len({r.icl for r in summary.rows}) > 1
    model_rows = [r for r in summary.rows if r.model]
    columns = sorted({(r.method, r.interpreter, r.max_cp, r.icl) for r in model_rows})
    cells = {(r.task, r.model, r.setting()): r for r in model_rows}
    tasks = list(dict.fromkeys(r.task for r in model_rows if r.task != OVERALL)) + [OVERALL]
    heads = []
    for column in columns:
        sample = next(r for r in model_rows if r.setting() == column)
        heads.append(_setting_label(sample, show_icl))
    out = ["## Model study", "",
           f"Success rate (%) per task and model ({', '.join(f'`{m}`' for m in models)}), n trials in brackets; "
           "one column per method, N_CP,max and ICL. Samples of one problem are independent model answers "
           "(seed S+k and the sample index in every request), so n counts problems × samples.", "",
           "| Task | Model | " + " | ".join(heads) + " |", "|---|---|" + "---|" * len(heads)]
    for task in tasks:
        for model in models:
            row_cells = []
            for column in columns:
                row = cells.get((task, model, column))
                row_cells.append(f"{percent(row.success_rate)} ({row.n})" if row else "–")
            if any(cell != "–" for cell in row_cells):
                out.append(f"| {task_label(task)} | `{model}` | " + " | ".join(row_cells) + " |")
    return out + [""]


def usage_section(summary: Summary) -> list[str]:
    """Calls, tokens, latency (and cost) per setting and model, and the sweep's total."""
    rows = [r for r in summary.overall_rows() if r.model_usage]
    if not rows:
        return []
    show_icl = len({r.icl for r in summary.rows}) > 1
    priced = summary.prices is not None
    head = "| Setting | Model | calls | cached | failed | prompt tokens | completion tokens | latency s |"
    rule = "|---|---|---|---|---|---|---|---|"
    if priced:
        head += " cost | spent |"
        rule += "---|---|"
    out = ["## Model usage", "",
           "Tokens of every answered call (cached and replayed answers included); `spent` prices only the calls "
           "that reached a model in this run." if priced else
           "Tokens of every answered call (cached and replayed answers included).", "", head, rule]
    for r in rows:
        out.append(_usage_line(_setting_label(r, show_icl), r.model, r.model_usage or {}, priced))
    if summary.model_usage and len(rows) > 1:
        out.append(_usage_line("**all**", "", summary.model_usage, priced))
    unpriced = sorted(set((summary.model_usage or {}).get("unpriced") or []))
    if priced and unpriced:
        out += ["", f"Not in the price table (not counted in the cost): {', '.join(f'`{m}`' for m in unpriced)}."]
    return out + [""]


def _usage_line(label: str, model: str, u: dict, priced: bool) -> str:
    line = (f"| {label} | {f'`{model}`' if model else '–'} | {u.get('calls', 0)} | {u.get('cached_calls', 0)} | "
            f"{u.get('failed_calls', 0)} | {u.get('prompt_tokens', 0)} | {u.get('completion_tokens', 0)} | "
            f"{u.get('latency_s', 0.0):.1f} |")
    if priced:
        line += f" {u.get('cost', 0.0):.4f} | {u.get('spent_cost', 0.0):.4f} |"
    return line
