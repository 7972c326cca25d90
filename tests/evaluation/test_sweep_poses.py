"""A sweep planned on perceived poses (eval --poses perceived): one poses setting per sweep, pinned
in DIR/poses.json, said in the report, and a resume that asks for other poses is refused."""

from __future__ import annotations

import json

from vilain_tamp.cli import main


def test_a_sweep_on_perceived_poses_is_pinned_and_said_in_the_report(tmp_path, capsys):
    out = tmp_path / "sweep"
    args = ["eval", "--tasks", "pick_and_place", "--problems", "1", "--max-cp", "0", "--workers", "1",
            "--no-progress", "--out", str(out)]
    assert main(args + ["--poses", "perceived", "--box-noise", "0.01"]) == 0
    assert json.loads((out / "poses.json").read_text()) == {"poses": "perceived", "box_noise": 0.01}
    report = (out / "report.md").read_text()
    assert "Planned on perceived poses" in report and "noise 0.01" in report
    (line,) = (out / "results.jsonl").read_text().splitlines()
    record = json.loads((out / json.loads(line)["episode"]).read_text())
    assert record["attempts"][0]["stats"]["perceived_poses"]  # the episode planned on what was perceived
    capsys.readouterr()
    assert main(args + ["--resume"]) == 2  # the true poses, on a sweep of perceived ones
    assert "resume with the same --poses" in capsys.readouterr().err


def test_a_sweep_asks_its_model_one_way_and_a_resume_must_ask_the_same(tmp_path, capsys):
    out = tmp_path / "sweep"
    out.mkdir()
    (out / "asking.json").write_text(json.dumps({"observation": "photo", "prompt_style": "authors",
                                                 "box_format": None}))
    args = ["eval", "--tasks", "pick_and_place", "--problems", "1", "--max-cp", "0", "--workers", "1",
            "--no-progress", "--out", str(out), "--resume"]
    assert main(args) == 2  # the project's prompts, on a sweep asked in the authors' style
    assert "prompt_style=authors" in capsys.readouterr().err
