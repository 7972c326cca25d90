"""The episode page of slice-and-serve problem 6, as `run --out DIR --report` writes it.

One real episode (rules interpreter, Fast Downward, MuJoCo, OMPL) runs once for the module: the
first two attempts fail for want of IK (a_bot over plate2, a_bot at the knife holder), the third
is verified. The page is read back with the standard library's HTML parser and its parts are
checked as a person would look for them: three attempts, decodable failure snapshots of the
right stages, the diff with each added CanNotReach fact linked to the feedback that caused it,
the animation frames with their scrubber, and nothing fetched from outside the file.
"""

from __future__ import annotations

import base64
import io
import json
import os
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from vilain_tamp.cli import main

os.environ.setdefault("MUJOCO_GL", "egl")

VOID = {"img", "input", "meta", "br", "hr", "link", "source", "wbr"}


@dataclass
class Node:
    """An element of the parsed page: tag, attributes, children and its own text."""

    tag: str
    attrs: dict[str, str]
    children: list["Node"] = field(default_factory=list)
    text: str = ""

    def walk(self):
        yield self
        for child in self.children:
            yield from child.walk()

    def find(self, tag: str | None = None, css: str | None = None, **attrs: str) -> list["Node"]:
        """Descendants (self included) with the tag, the class and the attribute values."""
        found = []
        for node in self.walk():
            if tag and node.tag != tag:
                continue
            if css and css not in node.attrs.get("class", "").split():
                continue
            if any(node.attrs.get(k.replace("_", "-")) != v for k, v in attrs.items()):
                continue
            found.append(node)
        return found

    def all_text(self) -> str:
        return self.text + "".join(child.all_text() for child in self.children)


class _Builder(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.root = Node("#document", {})
        self.stack = [self.root]

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        node = Node(tag, {k: v or "" for k, v in attrs})
        self.stack[-1].children.append(node)
        if tag not in VOID:
            self.stack.append(node)

    def handle_endtag(self, tag: str) -> None:
        for depth in range(len(self.stack) - 1, 0, -1):
            if self.stack[depth].tag == tag:
                del self.stack[depth:]
                return

    def handle_data(self, data: str) -> None:
        self.stack[-1].children.append(Node("#text", {}, text=data))


def parse(html: str) -> Node:
    builder = _Builder()
    builder.feed(html)
    builder.close()
    return builder.root


def decode(src: str) -> Image.Image:
    """The image of a data URI (the page embeds every picture)."""
    assert src.startswith("data:image/"), src[:40]
    header, payload = src.split(",", 1)
    assert header.endswith(";base64")
    image = Image.open(io.BytesIO(base64.b64decode(payload)))
    image.load()
    return image


@pytest.fixture(scope="module")
def episode(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Node]:
    out = tmp_path_factory.mktemp("ss6")
    code = main(["run", "--task", "slice_and_serve", "--problem", "6", "--out", str(out), "--report"])
    assert code == 0
    page = out / "index.html"
    assert page.is_file()
    return out, parse(page.read_text(encoding="utf-8"))


def attempts(dom: Node) -> list[Node]:
    return dom.find("section", "attempt")


def test_three_attempts_two_failed_then_verified(episode: tuple[Path, Node]) -> None:
    _, dom = episode
    found = attempts(dom)
    assert [a.attrs["data-index"] for a in found] == ["0", "1", "2"]
    verdicts = [a.find("h2")[0].all_text() for a in found]
    assert "failed" in verdicts[0] and "failed" in verdicts[1] and "verified plan found" in verdicts[2]
    assert "Slice the carrot and serve it on the second plate." in dom.find("blockquote")[0].all_text()
    observation = dom.find("figure", "observation")[0].find("img")[0]
    assert decode(observation.attrs["src"]).size == (960, 540)


def test_each_failed_attempt_shows_a_snapshot_of_its_reason(episode: tuple[Path, Node]) -> None:
    _, dom = episode
    expected = {0: "plan/serve_food_7/place_serve_food_7/compute ik", 1: "plan/equip_tool_4/grasp_equip_tool_4/compute ik"}
    for index, stage in expected.items():
        figures = attempts(dom)[index].find("figure", "snapshot")
        assert figures, f"attempt {index + 1} has no snapshot"
        first = figures[0]
        assert first.attrs["data-stage"] == stage and first.attrs["data-kind"] == "no_ik"
        assert "the reason" in first.all_text()
        for figure in figures:
            image = decode(figure.find("img")[0].attrs["src"])
            assert image.size == (640, 360)
            pixels = np.asarray(image.convert("RGB"), dtype=float)
            assert pixels.std() > 20  # a picture, not a blank frame
        assert "a_bot has no IK" in first.find("img")[0].attrs["alt"]
    assert not attempts(dom)[2].find("figure", "snapshot")


def test_the_diff_links_each_added_fact_to_the_feedback_that_caused_it(episode: tuple[Path, Node]) -> None:
    _, dom = episode
    ids = {node.attrs["id"] for node in dom.walk() if "id" in node.attrs}
    for index, fact in ((1, "(CanNotReach a_bot carrot plate2)"), (2, "(CanNotReach a_bot knife knife_holder)")):
        diff = attempts(dom)[index].find("div", "diff")[0]
        added = diff.find("li", "added")
        assert [li.attrs["data-fact"] for li in added] == [fact]
        assert added[0].attrs["data-section"] == "init"
        cause = added[0].find("a", "cause")[0].attrs["href"]
        assert cause == f"#attempt-{index}-feedback" and cause[1:] in ids
        assert "failed at step" in added[0].all_text()  # the note that explains it
        assert not diff.find("li", "removed")
    assert "nothing to compare" in attempts(dom)[0].all_text()


def test_failure_tree_trace_and_message(episode: tuple[Path, Node]) -> None:
    _, dom = episode
    first = attempts(dom)[0]
    tree = first.find("div", "failure-tree")[0]
    assert tree.find("details") and "73 failed" in tree.all_text()
    assert "no IK solution for a_bot at the pose for carrot plate2" in tree.all_text()
    trace = first.find("pre", "trace")[0]
    failed = trace.find("span", "bad")[0].all_text()
    assert "serve_food a_bot carrot cutting_board plate2 [FAILURE]" in failed
    assert "a_bot cannot reach the carrot at the plate2" in first.find("pre", "message")[0].all_text()


def test_the_final_plan_is_an_animation_with_a_scrubber(episode: tuple[Path, Node]) -> None:
    out, dom = episode
    animation = dom.find("div", id="animation")[0]
    frames = animation.find("img", "frame")
    assert len(frames) == int(animation.attrs["data-frames"]) > 8
    assert [f for f in frames if "on" in f.attrs["class"].split()] == frames[:1]
    for frame in (frames[0], frames[len(frames) // 2], frames[-1]):
        assert decode(frame.attrs["src"]).size == (480, 270)
    assert frames[0].attrs["data-action"] == "0" and frames[-1].attrs["data-action"] == "8"
    scrubber = dom.find("input", id="scrubber")[0]
    assert scrubber.attrs["type"] == "range" and scrubber.attrs["max"] == str(len(frames) - 1)
    assert dom.find("button", id="play")
    steps = dom.find("ol", "steps")[0].find("a")
    plan = json.loads((out / "episode.json").read_text())["plan"]
    assert [a.all_text() for a in steps] == plan
    assert "scrubber" in dom.find("script")[0].all_text()


def test_the_page_is_self_contained(episode: tuple[Path, Node]) -> None:
    out, dom = episode
    for node in dom.walk():
        for key in ("src", "href"):
            value = node.attrs.get(key, "")
            assert not value.startswith(("http:", "https:", "//")), (node.tag, value[:60])
    assert not dom.find("link") and all("src" not in s.attrs for s in dom.find("script"))
    assert (out / "index.html").stat().st_size < 3_000_000


def test_times_attempts_and_model_usage(episode: tuple[Path, Node]) -> None:
    _, dom = episode
    times = dom.find("h2", id="times")
    assert times
    rows = [tr.all_text() for tr in dom.find("tr")]
    assert any(row.startswith("all") and "total" in row for row in rows)
    assert "No model calls" in dom.find("p", "usage")[0].all_text()


def test_run_out_writes_one_key_frame_per_action(episode: tuple[Path, Node]) -> None:
    out, _ = episode
    files = sorted((out / "keyframes").glob("*.png"))
    assert [f.name[:3] for f in files] == [f"{i:02d}_" for i in range(1, 9)]
    assert files[0].name == "01_pick_a_bot_carrot_tray.png"
    with Image.open(files[-1]) as image:
        assert image.size == (640, 360)


def test_failure_records_carry_the_target_pose_of_the_moment(episode: tuple[Path, Node]) -> None:
    out, _ = episode
    record = json.loads((out / "episode.json").read_text())
    failures = record["attempts"][0]["feedback"]["failures"]
    no_ik = [f for f in failures if f["kind"] == "no_ik"]
    collisions = [f for f in failures if f["kind"] == "collision"]
    assert no_ik and all(np.asarray(f["details"]["target_tcp"]).shape == (4, 4) for f in no_ik)
    assert collisions and all(len(f["config"]) == 6 for f in collisions)


# ====================================================================== drawn from the record alone
def _page_of(path: Path) -> tuple[Node, int]:
    """The page of the record at `path`, read from the file, and the searches made while drawing it."""
    from vilain_tamp.motion.planning import searches_started
    from vilain_tamp.pages.episode_page import episode_page_html
    from vilain_tamp.pipeline.episode import EpisodeRecord

    before = searches_started()
    html = episode_page_html(EpisodeRecord.read(path), path)
    return parse(html), searches_started() - before


def test_the_failed_attempts_are_drawn_from_the_stored_moments_without_planning(episode: tuple[Path, Node]) -> None:
    out, _ = episode
    record = json.loads((out / "episode.json").read_text())
    for attempt in record["attempts"][:2]:
        feedback = attempt["feedback"]
        assert len(feedback["moments"]) >= 1
        assert {f["moment"] for f in feedback["failures"] if "moment" in f} == set(range(len(feedback["moments"])))
    dom, searches = _page_of(out / "episode.json")
    assert searches == 0
    for index, stage in ((0, "plan/serve_food_7/place_serve_food_7/compute ik"),
                         (1, "plan/equip_tool_4/grasp_equip_tool_4/compute ik")):
        figures = attempts(dom)[index].find("figure", "snapshot")
        assert figures[0].attrs["data-stage"] == stage and "the reason" in figures[0].all_text()
        assert np.asarray(decode(figures[0].find("img")[0].attrs["src"]).convert("RGB"), dtype=float).std() > 20


def test_a_record_written_before_stored_moments_says_so_instead_of_planning(
        episode: tuple[Path, Node], tmp_path: Path) -> None:
    out, _ = episode
    record = json.loads((out / "episode.json").read_text())
    for attempt in record["attempts"]:
        if attempt["feedback"]:
            attempt["feedback"].pop("moments", None)
            for failure in attempt["feedback"]["failures"]:
                failure.pop("moment", None)
    (tmp_path / "trajectories.json").write_bytes((out / "trajectories.json").read_bytes())
    (tmp_path / "episode.json").write_text(json.dumps(record), encoding="utf-8")
    dom, searches = _page_of(tmp_path / "episode.json")
    assert searches == 0
    for section in attempts(dom)[:2]:
        assert not section.find("figure", "snapshot")
        notes = [p.all_text() for p in section.find("p", "muted")]
        assert "no snapshots: this record predates stored failure moments" in notes


def test_a_malformed_stored_moment_is_one_line_saying_where(episode: tuple[Path, Node], tmp_path: Path,
                                                              capsys: pytest.CaptureFixture) -> None:
    out, _ = episode
    record = json.loads((out / "episode.json").read_text())
    record["attempts"][1]["feedback"]["moments"][0]["joints"]["a_bot"] = [0.0, 1.0]
    (tmp_path / "episode.json").write_text(json.dumps(record), encoding="utf-8")
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert "attempts[1].feedback.moments[0].joints.a_bot: expected a list of 6 finite numbers, got [0.0, 1.0]" in err


def test_a_verified_record_without_trajectories_says_the_animation_is_not_available_without_planning(
        episode: tuple[Path, Node], tmp_path: Path) -> None:
    from vilain_tamp.pages.episode_page import NO_TRAJECTORIES

    out, _ = episode
    record = json.loads((out / "episode.json").read_text())
    assert record["success"] and record.pop("trajectories_file")
    (tmp_path / "episode.json").write_text(json.dumps(record), encoding="utf-8")
    dom, searches = _page_of(tmp_path / "episode.json")
    assert searches == 0
    assert not dom.find("div", id="animation") and not dom.find("img", "frame")
    notes = [p.all_text() for p in dom.find("p", "muted")]
    assert NO_TRAJECTORIES in notes and "trajectories file" in NO_TRAJECTORIES and "--out" in NO_TRAJECTORIES
    steps = [li.all_text() for li in dom.find("ol", "steps")[0].find("li")]
    assert steps == record["plan"]
    assert len(attempts(dom)) == 3 and attempts(dom)[0].find("figure", "snapshot")  # everything else is shown
    assert dom.find("h2", id="times")
