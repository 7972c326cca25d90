"""`vilain-tamp report`, `run --report` and `tamp --out`: pages and pictures from the command line.

A one-attempt pick-and-place episode (a second or two) is the stored episode here; the full
three-attempt page is checked in tests/pages/test_episode_page.py. `tamp --out` is run on the
problem slice-and-serve 6 reaches after its first revision, whose step 4 has no IK for a_bot
at the knife holder, and on a pick-and-place example that succeeds.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
from pathlib import Path

import pytest
from PIL import Image

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.cli import main

os.environ.setdefault("MUJOCO_GL", "egl")

#: slice_and_serve/06 as the rules interpreter writes it after its first revision
REVISED_SS6 = """(define (problem slice_and_serve_06)
  (:domain cooking)
  (:objects
    a_bot b_bot - robot
    tray cutting_board knife_holder plate plate2 bowl - location
    carrot - food
    knife - tool
  )
  (:init
    (At carrot tray) (At knife knife_holder) (CanNotReach a_bot carrot plate2)
    (HandEmpty a_bot) (HandEmpty b_bot) (isNotFree knife_holder) (isNotFree tray)
    (isWorkspace cutting_board) (ToolHolder knife_holder)
  )
  (:goal (and (isSliced carrot) (Served carrot plate2)))
)
"""


def cli(capsys: pytest.CaptureFixture, *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except SystemExit as stop:
        code = stop.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(scope="module")
def stored(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("pp1")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert main(["run", "--task", "pick_and_place", "--problem", "1", "--max-cp", "0", "--out", str(out), "--json"]) == 0
    (out / "stdout.txt").write_text(printed.getvalue(), encoding="utf-8")
    return out


def test_report_writes_the_page_beside_the_episode(stored: Path, capsys: pytest.CaptureFixture) -> None:
    code, out, _ = cli(capsys, "report", str(stored), "--no-pictures", "--out", str(stored / "plain.html"))
    assert code == 0 and f"wrote {stored / 'plain.html'}" in out
    html = (stored / "plain.html").read_text(encoding="utf-8")
    assert html.count('<section class="attempt"') == 1 and "(pick " in html
    assert "<img" not in html and 'id="times"' in html


def test_run_json_with_out_keeps_stdout_json_and_writes_key_frames(stored: Path) -> None:
    assert json.loads((stored / "stdout.txt").read_text())["success"] is True  # the notes went to stderr
    frames = sorted((stored / "keyframes").glob("*.png"))
    record = json.loads((stored / "episode.json").read_text())
    assert len(frames) == len(record["plan"]) >= 2
    with Image.open(frames[0]) as image:
        assert image.size == (640, 360)


def test_report_of_a_directory_without_an_episode_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, out, err = cli(capsys, "report", str(tmp_path))
    assert code == 2 and len(err.strip().splitlines()) == 1 and "no episode.json" in err
    assert not (tmp_path / "index.html").exists()


def test_run_report_needs_out(capsys: pytest.CaptureFixture) -> None:
    code, out, err = cli(capsys, "run", "--task", "pick_and_place", "--problem", "1", "--report")
    assert code == 2 and "--report needs --out" in err and "Traceback" not in err
    assert out == ""  # refused at the door: no episode ran


def test_tamp_out_writes_snapshots_of_its_failure(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    problem = tmp_path / "revised.pddl"
    problem.write_text(REVISED_SS6, encoding="utf-8")
    scene = load_problem("slice_and_serve", 6).scene_path
    code, out, _ = cli(capsys, "tamp", str(problem), "--scene", str(scene), "--out", str(tmp_path / "shots"))
    assert code == 1 and "wrote 1 failure snapshot" in out
    index = json.loads((tmp_path / "shots" / "snapshots.json").read_text())
    assert [entry["file"] for entry in index] == ["snapshot_01_step4_no_ik.png"]
    first = index[0]
    assert first["stage"] == "plan/equip_tool_4/grasp_equip_tool_4/compute ik" and first["reason"]
    assert first["robot"] == "a_bot" and "knife_holder" in first["labels"]
    with Image.open(tmp_path / "shots" / first["file"]) as image:
        assert image.size == (640, 360)


def test_tamp_out_of_a_verified_plan_writes_its_key_frames(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, out, _ = cli(capsys, "tamp", "pick_and_place", "--scene", "pick_place_apple", "--out", str(tmp_path))
    assert code == 0 and "key frames" in out
    assert len(list((tmp_path / "keyframes").glob("*.png"))) >= 2
