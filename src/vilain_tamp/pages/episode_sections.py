"""The parts of the episode page about one attempt: problem diff, plan, failure tree, trace,
message and snapshots. Each function returns an HTML fragment from plain record data."""

from __future__ import annotations

from collections import Counter
from typing import Any, Sequence

from vilain_tamp.pages.html import TreeNode, data_uri, esc, pre, tree
from vilain_tamp.pages.problem_diff import ProblemDiff
from vilain_tamp.pages.snapshots import Snapshots

__all__ = ["attempt_section", "diff_html", "failure_tree", "snapshots_html", "trace_html"]

#: stage comments shown per tree node before "and N others"
MAX_COMMENTS = 6


def attempt_label(attempt: Any) -> str:
    return "initial problem" if attempt.index == 0 else f"revision {attempt.index}"


def feedback_anchor(index: int) -> str:
    return f"attempt-{index + 1}-feedback"


def diff_html(diff: ProblemDiff | None, previous_index: int | None) -> str:
    """Added and removed facts per section; each change links to the feedback that caused it."""
    if previous_index is None:
        return '<p class="muted">The first problem: nothing to compare with.</p>'
    if diff is None or diff.empty:
        return f'<div class="diff"><p class="muted">Same problem as attempt {previous_index + 1}.</p></div>'
    link = f'<a href="#{feedback_anchor(previous_index)}">the feedback of attempt {previous_index + 1}</a>'
    parts = [f'<div class="diff"><p>Changes against attempt {previous_index + 1}, made from {link}:</p>']
    if diff.lines:
        parts.append(pre("\n".join(diff.lines)) + "</div>")
        return "".join(parts)
    for section, title in (("objects", "objects"), ("init", "initial state"), ("goal", "goal")):
        items = []
        for change in diff.of(section, "added") + diff.of(section, "removed"):
            sign = "+" if change.change == "added" else "−"
            why = f' <span class="why">— {esc(_reason(change.note, change.fact))}</span>' if change.note else ""
            items.append(f'<li class="{change.change}" data-section="{section}" data-fact="{esc(change.fact)}">'
                         f'<code>{sign} {esc(change.fact)}</code> <a class="cause" href="#{feedback_anchor(previous_index)}">'
                         f'(feedback {previous_index + 1})</a>{why}</li>')
        if items:
            parts.append(f"<h4>{esc(title)}</h4><ul>{''.join(items)}</ul>")
    if not diff.changes:
        parts.append('<p class="muted">No fact changed.</p>')
    parts.append("</div>")
    return "".join(parts)


def _reason(note: str, fact: str) -> str:
    """A note without its leading "added FACT: " (the fact is shown beside it already)."""
    for verb in ("added", "removed"):
        prefix = f"{verb} {fact}: "
        if note.lower().startswith(prefix.lower()):
            return note[len(prefix):]
    return note


def failure_tree(failures: Sequence[dict[str, Any]], reason: str | None = None) -> str:
    """The stored stage failures as a collapsible tree of stage paths, with counts per kind and
    the comments (with how often each occurred); branches holding the reason's kind are open."""
    if not failures:
        return '<p class="muted">No stage failures were stored.</p>'
    root: dict[str, Any] = {"children": {}, "failures": [], "type": ""}
    for failure in failures:
        node = root
        for name in failure.get("stage_path") or ["?"]:
            node = node["children"].setdefault(name, {"children": {}, "failures": [], "type": ""})
        node["failures"].append(failure)
        node["type"] = failure.get("stage_type") or node["type"]

    def all_failures(node: dict[str, Any]) -> list[dict[str, Any]]:
        return node["failures"] + [f for child in node["children"].values() for f in all_failures(child)]

    def build(name: str, node: dict[str, Any]) -> TreeNode:
        below = all_failures(node)
        kinds = Counter(f.get("kind", "?") for f in below)
        count = f"{len(below)} failed: " + ", ".join(f"{k} ×{n}" for k, n in kinds.most_common())
        comments = Counter(f.get("comment", "") for f in node["failures"])
        shown = [c if n == 1 else f"{c} (×{n})" for c, n in comments.most_common(MAX_COMMENTS)]
        if len(comments) > MAX_COMMENTS:
            shown.append(f"and {len(comments) - MAX_COMMENTS} other comments")
        label = f"{name} ({node['type']})" if node["type"] else name
        return TreeNode(label, count, shown, [build(n, c) for n, c in node["children"].items()],
                        open=bool(reason) and reason in kinds, css_class="stage")

    return f'<div class="failure-tree">{tree([build(n, c) for n, c in root["children"].items()])}</div>'


def trace_html(trace: str) -> str:
    """The execution trace with the failed step marked."""
    lines = []
    for line in trace.splitlines():
        text = esc(line)
        lines.append(f'<span class="bad">{text}</span>' if "[FAILURE]" in line else text)
    return '<pre class="trace">' + "\n".join(lines) + "</pre>"


def snapshots_html(found: Snapshots | None) -> str:
    """The snapshots as figures, the reason first."""
    if found is None:
        return ""
    note = f'<p class="muted">{esc(found.note)}</p>' if found.note else ""

    def figure(snapshot: Any) -> str:
        tag = "the reason" if snapshot.reason else "decisive"
        src = data_uri(snapshot.jpeg(), "image/jpeg")
        return (f'<figure class="snapshot" data-kind="{esc(snapshot.kind)}" data-stage="{esc(snapshot.stage)}">'
                f'<img src="{src}" alt="{esc(snapshot.caption)}" width="{snapshot.rgb.shape[1]}" '
                f'height="{snapshot.rgb.shape[0]}"><figcaption><b>{esc(tag)}</b>: <code>{esc(snapshot.stage)}</code>, '
                f'{snapshot.count} × {esc(snapshot.kind)}. {esc(snapshot.comment)}</figcaption></figure>')

    return note + "".join(figure(s) for s in found.items)


def _plan_html(plan: Sequence[str], failed_step: int | None) -> str:
    if not plan:
        return '<p class="muted">No plan.</p>'
    items = []
    for i, step in enumerate(plan, 1):
        mark = ' class="bad"' if i == failed_step else ""
        items.append(f"<li{mark}><code>{esc(step)}</code>{' ← failed here' if i == failed_step else ''}</li>")
    return f'<ol class="plan">{"".join(items)}</ol>'


def attempt_section(attempt: Any, diff: ProblemDiff | None, previous_index: int | None,
                    snapshots: Snapshots | None) -> str:
    """One attempt: verdict and notes; left the problem's diff, the plan (as the trace, with
    [FAILURE], when it failed) and the message; right the snapshots and the failure tree."""
    n = attempt.index + 1
    verdict = '<span class="ok">verified plan found</span>' if attempt.success else '<span class="bad">failed</span>'
    head = [f'<section class="attempt" id="attempt-{n}" data-index="{attempt.index}">',
            f"<h2>Attempt {n} ({esc(attempt_label(attempt))}): {verdict}</h2>"]
    left, right = [], []
    if attempt.notes:
        left.append('<ul class="notes">' + "".join(f"<li>{esc(note)}</li>" for note in attempt.notes) + "</ul>")
    if attempt.interpreter_error:
        left.append(f'<p class="bad">interpreter error: {esc(attempt.interpreter_error)}</p>')
    if attempt.problem_text:
        left.append("<h3>Problem</h3>" + diff_html(diff, previous_index))
        left.append(f"<details><summary>the whole problem ({len(attempt.problem_text.splitlines())} lines)</summary>"
                    f"{pre(attempt.problem_text, 'pddl')}</details>")
    feedback = attempt.feedback.to_dict() if attempt.feedback else {}  # the page shows what the record holds
    if feedback.get("trace"):
        left.append("<h3>Plan and execution trace</h3>" + trace_html(feedback["trace"]))
    else:
        left.append("<h3>Plan</h3>" + _plan_html(attempt.plan, feedback.get("failed_step")))
    if feedback:
        what = " / ".join(str(v) for v in (feedback.get("source"), feedback.get("kind"), feedback.get("reason")) if v)
        left.append(f'<h3 id="{feedback_anchor(attempt.index)}">Feedback <span class="muted">({esc(what)})</span></h3>'
                    f'<h4>Message</h4>{pre(feedback.get("message", ""), "message")}')
        shots = snapshots_html(snapshots)
        if shots:
            right.append("<h3>Snapshots of the failure</h3>" + shots)
        failures = feedback.get("failures") or []
        if failures:
            right.append(f"<h3>Failure tree ({len(failures)} stage failures)</h3>" + failure_tree(failures, feedback.get("reason")))
        if feedback.get("summary"):
            right.append(f"<details><summary>the summary as the interpreter reads it</summary>{pre(feedback['summary'])}</details>")
    columns = (f'<div class="cols"><div class="left">{"".join(left)}</div><div class="right feedback">{"".join(right)}</div></div>'
               if right else f'<div class="cols single"><div class="left">{"".join(left)}</div></div>')
    return "".join(head) + columns + "</section>"
