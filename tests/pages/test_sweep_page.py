"""The sweep page DIR/index.html: the report's figures and tables, a row per episode, offline.

Results lines are written by hand (as the harness writes them) and the report rebuilt from them,
so the page is checked against known rows: one per line, each linking to its record, or to its
episode page once one exists; failure text escaped; nothing loaded from the network. `eval
--report-only` writes the page with the report.
"""

from __future__ import annotations

import json
import os
import shutil
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import pytest

from vilain_tamp.cli import main
from vilain_tamp.evaluation.outputs import rebuild
from vilain_tamp.pages.sweep_page import SWEEP_PAGE_NAME, write_sweep_page
from vilain_tamp.pages.sweep_page_markdown import markdown_to_html

os.environ.setdefault("MUJOCO_GL", "egl")


def _line(task: str, problem: int, max_cp: int, success: bool, **extra: Any) -> dict[str, Any]:
    key = f"{task}-{problem:02d}-vilain-tamp-rules-cp{max_cp}-icl0-s0"
    line = {"task": task, "problem": problem, "method": "vilain-tamp", "interpreter": "rules", "max_cp": max_cp,
            "icl": 0, "sample": 0, "seed": 0, "instruction": "Put the apple on the plate.", "paraphrase": 0,
            "success": success, "plan_found": success, "goal_reached_on_ground_truth": True if success else None,
            "tp_attempts": 1 if success else 2, "mp_attempts": 1 if success else 2, "attempts": 1, "plan_length": 2,
            "time": {"total_s": 1.5 if success else 12.25, "model_s": 0.0, "task_planning_s": 0.3,
                     "motion_planning_s": 1.0},
            "failure_mode": None if success else "manipulation_planning", "problem_quality": None,
            "model_usage": None, "error": None, "episode": f"episodes/{key}.json",
            "failure_kind": None if success else "no_ik"}
    line.update(extra)
    return line


class _Rows(HTMLParser):
    """The episode table's rows as lists of (text, attributes, link) cells, and every URL."""

    def __init__(self) -> None:
        super().__init__()
        self.rows: list[list[tuple[str, dict, str | None]]] = []
        self.urls: list[str] = []
        self._in_table = self._in_body = False
        self._cell: list[Any] | None = None

    def handle_starttag(self, tag: str, attrs: list) -> None:
        attributes = dict(attrs)
        self.urls += [attributes[k] for k in ("src", "href") if k in attributes]
        if tag == "table" and attributes.get("id") == "episodes":
            self._in_table = True
        elif self._in_table and tag == "tbody":
            self._in_body = True
        elif self._in_body and tag == "tr":
            self.rows.append([])
        elif self._in_body and tag == "td":
            self._cell = ["", attributes, None]
        elif self._cell is not None and tag == "a":
            self._cell[2] = attributes.get("href")

    def handle_endtag(self, tag: str) -> None:
        if tag == "td" and self._cell is not None:
            text, attributes, link = self._cell
            self.rows[-1].append((text, attributes, link))
            self._cell = None
        elif tag == "table":
            self._in_table = self._in_body = False

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell[0] += data


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three results lines, out of key order, and the report rebuilt from them (once: figures take a while)."""
    directory = tmp_path_factory.mktemp("sweep")
    lines = [_line("slice_food", 2, 3, True), _line("pick_and_place", 1, 0, False, failure_kind="<script>x</script>"),
             _line("pick_and_place", 1, 3, True)]
    (directory / "results.jsonl").write_text("".join(json.dumps(line) + "\n" for line in lines))
    (directory / "episodes").mkdir()
    rebuild(directory)
    return directory


@pytest.fixture
def sweep(built: Path, tmp_path: Path) -> Path:
    """A copy of the built sweep each test may change."""
    shutil.copytree(built, tmp_path / "sweep")
    return tmp_path / "sweep"


def _parse(path: Path) -> _Rows:
    rows = _Rows()
    rows.feed(path.read_text(encoding="utf-8"))
    return rows


def test_a_row_per_episode_in_key_order_linking_its_record(sweep: Path) -> None:
    page = write_sweep_page(sweep)
    assert page == sweep / SWEEP_PAGE_NAME
    rows = _parse(page).rows
    assert [[text for text, _, _ in row[:8]] for row in rows] == [
        ["Pick and Place", "1", "ViLaIn-TAMP (rules, true state), No-CP", "no",
         "(2) manipulation planning failure: <script>x</script>", "2", "2", "12.25"],
        ["Pick and Place", "1", "ViLaIn-TAMP (rules, true state), CP (N=3)", "yes", "–", "1", "1", "1.50"],
        ["Slice Food", "2", "ViLaIn-TAMP (rules, true state), CP (N=3)", "yes", "–", "1", "1", "1.50"],
    ]
    links = [row[8][2] for row in rows]
    assert links == ["episodes/pick_and_place-01-vilain-tamp-rules-cp0-icl0-s0.json",
                     "episodes/pick_and_place-01-vilain-tamp-rules-cp3-icl0-s0.json",
                     "episodes/slice_food-02-vilain-tamp-rules-cp3-icl0-s0.json"]
    assert rows[0][7][1]["data-sort"] == "12.250000" and rows[2][0][1]["data-sort"].endswith("slice_food")
    assert "<script>x</script>" not in page.read_text()  # record text is escaped


def test_a_row_links_the_episode_page_once_there_is_one(sweep: Path) -> None:
    (sweep / "episodes" / "slice_food-02-vilain-tamp-rules-cp3-icl0-s0.html").write_text("<html></html>")
    nested = sweep / "episodes" / "pick_and_place-01-vilain-tamp-rules-cp3-icl0-s0"
    nested.mkdir()
    (nested / "index.html").write_text("<html></html>")
    rows = _parse(write_sweep_page(sweep)).rows
    assert [(row[8][0], row[8][2]) for row in rows] == [
        ("record", "episodes/pick_and_place-01-vilain-tamp-rules-cp0-icl0-s0.json"),
        ("page", "episodes/pick_and_place-01-vilain-tamp-rules-cp3-icl0-s0/index.html"),
        ("page", "episodes/slice_food-02-vilain-tamp-rules-cp3-icl0-s0.html"),
    ]
    custom = _parse(write_sweep_page(sweep, link=lambda out, line: f"x/{line.key.problem}.html")).rows
    assert [row[8][2] for row in custom] == ["x/1.html", "x/1.html", "x/2.html"]


def test_the_report_figures_and_tables_are_on_the_page_and_nothing_is_fetched(sweep: Path) -> None:
    page = write_sweep_page(sweep)
    text = page.read_text()
    for png in ("success_by_task.png", "failure_modes.png", "success_vs_cp.png"):
        assert f'<img src="{png}"' in text and (sweep / png).is_file()
    assert '<table class="report">' in text and "<th>%SR</th>" in text
    assert "sortBy" in text and 'type="search"' in text  # sorting and filtering, inline
    urls = _parse(page).urls
    assert urls and not [u for u in urls if u.startswith(("http:", "https:", "//"))]
    assert "<link" not in text and "<script src" not in text


def test_eval_report_only_writes_the_page(sweep: Path, capsys: pytest.CaptureFixture) -> None:
    (sweep / SWEEP_PAGE_NAME).unlink(missing_ok=True)
    assert main(["eval", "--out", str(sweep), "--report-only", "--no-progress"]) == 0
    assert f"{sweep / SWEEP_PAGE_NAME}" in capsys.readouterr().out
    assert len(_parse(sweep / SWEEP_PAGE_NAME).rows) == 3


def test_the_markdown_of_the_report_becomes_html_with_text_escaped() -> None:
    text = ("# Title\n\nA `code <b>` and **bold** [link](javascript:alert(1)) ![fig](a.png)\n\n"
            "| A | B |\n|---|---|\n| 1 & 2 | <i> |\n\n- one\n- two\n|not a table\n")
    out = markdown_to_html(text, heading_offset=1)
    assert "<h2>Title</h2>" in out
    assert "<code>code &lt;b&gt;</code>" in out and "<strong>bold</strong>" in out
    assert '<a href="#">link</a>' in out and '<img src="a.png" alt="fig">' in out
    assert "<td>1 &amp; 2</td><td>&lt;i&gt;</td>" in out
    assert "<ul><li>one</li><li>two</li></ul>" in out and "<p>|not a table</p>" in out
