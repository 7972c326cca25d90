"""DIR/index.html of a sweep: the report's tables and figures, and one row per episode.

One self-contained file beside report.md, readable from disk without a server: no CDN, no
network, a few lines of inline JavaScript sort and filter the episode table. It is rebuilt from
results.jsonl and report.md alone (like the report), so `eval --report-only` rewrites it too.
Each row links to its episode: its page when one was written beside the record, else the record
itself (`episode_link`, a parameter of `write_sweep_page` so the target can be switched).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from vilain_tamp.evaluation.keys import task_rank
from vilain_tamp.evaluation.labels import MODE_LABELS, cp_label, method_label, task_label
from vilain_tamp.evaluation.report import REPORT_NAME
from vilain_tamp.evaluation.result_line import ResultLine
from vilain_tamp.evaluation.results_file import RESULTS_NAME, read_results
from vilain_tamp.pages.html import esc, page
from vilain_tamp.pages.sweep_page_markdown import markdown_to_html
from vilain_tamp.pages.sweep_page_script import SCRIPT, STYLE

__all__ = ["SWEEP_PAGE_NAME", "EpisodeLink", "episode_link", "render_sweep_page", "write_sweep_page"]

SWEEP_PAGE_NAME = "index.html"

#: (sweep directory, result line) -> the href of the episode, relative to the sweep directory
EpisodeLink = Callable[[Path, ResultLine], str]


def _record_path(line: ResultLine) -> Path:
    return Path(line.episode) if line.episode else Path("episodes") / f"{line.key.slug()}.json"


def episode_link(out: Path, line: ResultLine) -> str:
    """The episode's page when one exists (`episodes/<key>.html` or `episodes/<key>/index.html`),
    else its record `episodes/<key>.json`: the sweep page never waits for pages to be written."""
    record = _record_path(line)
    for candidate in (record.with_suffix(".html"), record.with_suffix("") / "index.html"):
        if (out / candidate).is_file():
            return candidate.as_posix()
    return record.as_posix()


@dataclass(frozen=True)
class Cell:
    """One cell: its text, the value it sorts by (numbers as text), and an optional link."""

    text: str
    sort: str | None = None
    href: str | None = None
    css_class: str = ""

    def html(self) -> str:
        sort = f' data-sort="{esc(self.sort)}"' if self.sort is not None else ""
        klass = f' class="{esc(self.css_class)}"' if self.css_class else ""
        text = esc(self.text)
        if self.href is not None:
            text = f'<a href="{esc(self.href)}">{text}</a>'
        return f"<td{sort}{klass}>{text}</td>"


#: the columns of the episode table: (heading, numeric?)
COLUMNS: tuple[tuple[str, bool], ...] = (
    ("Task", False), ("Problem", True), ("Setting", False), ("Success", False), ("Failure mode", False),
    ("#TP", True), ("#MP", True), ("Time s", True), ("Episode", False),
)


def _failure(line: ResultLine) -> str:
    if line.success:
        return "–"
    mode = MODE_LABELS.get(line.failure_mode or "", line.failure_mode or "failed")
    return f"{mode}: {line.failure_kind}" if line.failure_kind else mode


def _setting(line: ResultLine, show_icl: bool, show_sample: bool) -> str:
    key = line.key
    text = f"{method_label(key.method, key.interpreter, key.icl, show_icl)}, {cp_label(key.max_cp)}"
    return text + (f", sample {key.sample}" if show_sample else "")


def _row(line: ResultLine, href: str, show_icl: bool, show_sample: bool) -> list[Cell]:
    key = line.key
    total = line.time.total_s or 0.0
    return [
        Cell(task_label(key.task), f"{_task_rank(key.task)}"),
        Cell(str(key.problem), str(key.problem)),
        Cell(_setting(line, show_icl, show_sample)),
        Cell("yes" if line.success else "no", css_class="ok" if line.success else "bad"),
        Cell(_failure(line)),
        Cell(str(line.tp_attempts), str(line.tp_attempts)),
        Cell(str(line.mp_attempts), str(line.mp_attempts)),
        Cell(f"{total:.2f}", f"{total:.6f}"),
        Cell("page" if href.endswith(".html") else "record", key.slug(), href),
    ]


def _task_rank(task: str) -> str:
    return f"{task_rank(task):02d} {task}"


NUMBER_INPUT = ' class="num"'


def _episode_table(out: Path, lines: list[ResultLine], link: EpisodeLink) -> str:
    show_icl = len({line.key.icl for line in lines}) > 1
    show_sample = len({line.key.sample for line in lines}) > 1
    head = "".join(f'<th data-type="{"num" if numeric else "text"}" aria-sort="none" tabindex="0">'
                   f"{esc(name)}</th>" for name, numeric in COLUMNS)
    filters = "".join(
        f'<th><input type="search" aria-label="filter {esc(name)}"{NUMBER_INPUT if numeric else ""} '
        f'placeholder="{"&gt;2" if numeric else "filter"}"></th>' for name, numeric in COLUMNS)
    body = []
    for line in lines:
        cells = _row(line, link(out, line), show_icl, show_sample)
        body.append("<tr>" + "".join(c.html() for c in cells) + "</tr>")
    return (f'<table id="episodes"><thead><tr>{head}</tr><tr class="filters">{filters}</tr></thead>'
            f"<tbody>\n" + "\n".join(body) + "\n</tbody></table>")


def render_sweep_page(out: Path, link: EpisodeLink = episode_link) -> str:
    """The page's HTML for the sweep in `out` (results.jsonl, report.md and its figures)."""
    results = read_results(out / RESULTS_NAME)
    lines = sorted(results.lines, key=lambda line: line.key.sort_key())
    succeeded = sum(line.success for line in lines)
    report_path = out / REPORT_NAME
    report = (markdown_to_html(report_path.read_text(encoding="utf-8"), heading_offset=1)
              if report_path.is_file() else
              "<p>No report.md yet: <code>vilain-tamp eval --out DIR --report-only</code> writes it.</p>")
    skipped = (f'<p class="bad">{len(results.skipped)} unreadable lines of results.jsonl were skipped.</p>'
               if results.skipped else "")
    title = f"Sweep {out.resolve().name}"
    body = "\n".join([
        f"<header><h1>{esc(title)}</h1>",
        f"<p>{len(lines)} episodes, {succeeded} succeeded. "
        '<a href="#episodes-section">Episodes</a> · <a href="#report">Report</a> · '
        '<a href="summary.json">summary.json</a> · <a href="results.jsonl">results.jsonl</a></p></header>',
        skipped,
        '<section id="episodes-section"><h2>Episodes</h2>',
        '<p class="muted">Click a heading to sort (again to reverse); type in the boxes under the headings to '
        "filter (text: contains; numbers: also &gt;, &lt;, &gt;=, &lt;=, =). Showing "
        f'<span id="shown">{len(lines)}</span> of {len(lines)}.</p>',
        _episode_table(out, lines, link), "</section>",
        f'<section id="report">{report}</section>',
    ])
    return page(title, body, css=STYLE, script=SCRIPT)


def write_sweep_page(out: Path, link: EpisodeLink = episode_link) -> Path:
    """Write out/index.html (see `render_sweep_page`) and return its path."""
    path = Path(out) / SWEEP_PAGE_NAME
    path.write_text(render_sweep_page(Path(out), link), encoding="utf-8")
    return path
