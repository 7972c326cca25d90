"""A sweep is one environment: environment.json, summary.json and the report name it, and `eval --resume`
in a changed environment is refused in one line (exit 2) unless --allow-environment-change.

The change is simulated honestly: the sweep is real (pick_and_place 1 and 2, N_CP,max 0), then its
stored fingerprint is edited on disk to say it ran with MuJoCo 0.0.0, as if MuJoCo had been upgraded
since. Resumes drop the second episode's line first, so a resume has one episode to run.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import pytest

from tests.evaluation.conftest import run_eval
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.errors import InputError
from vilain_tamp.evaluation.sweep_environment import pin_environment, read_environments

SWEEP = ("--tasks", "pick_and_place", "--problems", "1,2", "--max-cp", "0", "--workers", "1")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("sweep")
    from vilain_tamp.cli import main

    assert main(["eval", *SWEEP, "--no-progress", "--out", str(out)]) == 0
    return out


def _interrupted(sweep: Path, tmp_path: Path, **environment: object) -> Path:
    """A copy of the sweep as if killed after its first episode, its stored fingerprint edited."""
    out = tmp_path / "sweep"
    shutil.copytree(sweep, out)
    results = out / "results.jsonl"
    results.write_text(results.read_text().splitlines()[0] + "\n")
    stored = json.loads((out / "environment.json").read_text())
    stored["environments"][0].update(environment)
    (out / "environment.json").write_text(json.dumps(stored))
    return out


def test_the_sweep_records_its_environment_everywhere(sweep: Path) -> None:
    here = current_environment().to_dict()
    assert json.loads((sweep / "environment.json").read_text()) == {"version": 1, "environments": [here]}
    assert json.loads((sweep / "summary.json").read_text())["environments"] == [here]
    for line in (sweep / "results.jsonl").read_text().splitlines():
        record = json.loads((sweep / json.loads(line)["episode"]).read_text())
        assert record["environment"] == here  # collected in the worker, the same code and engines
    report = (sweep / "report.md").read_text()
    assert f"Environment: {current_environment().describe()}." in report


def test_a_resume_with_another_mujoco_is_refused_in_one_line(sweep: Path, tmp_path: Path, capsys) -> None:
    out = _interrupted(sweep, tmp_path, mujoco="0.0.0")
    code, stdout, stderr = run_eval(capsys, *SWEEP, "--resume", "--out", str(out))
    assert code == 2 and stdout == ""
    assert stderr.splitlines() == [
        f"vilain-tamp eval: error: the sweep in {out} was run with mujoco 0.0.0, this environment has mujoco "
        f"{current_environment().mujoco}; pass --allow-environment-change to resume anyway"]
    assert len((out / "results.jsonl").read_text().splitlines()) == 1  # nothing ran
    assert read_environments(out)[0].mujoco == "0.0.0"


def test_allowed_the_resume_goes_on_and_the_summary_lists_both(sweep: Path, tmp_path: Path, capsys) -> None:
    out = _interrupted(sweep, tmp_path, mujoco="0.0.0")
    code, stdout, stderr = run_eval(capsys, *SWEEP, "--resume", "--allow-environment-change", "--out", str(out))
    assert code == 0 and "ran 1 of 2 episodes (1 already recorded)" in stdout
    assert "now holds episodes of 2 environments" in stderr
    here = current_environment().to_dict()
    listed = json.loads((out / "summary.json").read_text())["environments"]
    assert listed == [{**here, "mujoco": "0.0.0"}, here]
    assert "its episodes ran in 2" in (out / "report.md").read_text()
    code, _, _ = run_eval(capsys, *SWEEP, "--resume", "--out", str(out))  # that environment is the sweep's now
    assert code == 0 and json.loads((out / "summary.json").read_text())["environments"] == listed


def test_a_sweep_from_before_environments_needs_the_flag(sweep: Path, tmp_path: Path, capsys) -> None:
    out = _interrupted(sweep, tmp_path)
    (out / "environment.json").unlink()
    code, _, stderr = run_eval(capsys, *SWEEP, "--report-only", "--out", str(out))
    assert code == 0 and json.loads((out / "summary.json").read_text())["environments"] == [None]
    code, _, stderr = run_eval(capsys, *SWEEP, "--resume", "--out", str(out))
    assert code == 2 and len(stderr.splitlines()) == 1 and "does not record its environment" in stderr


def test_a_malformed_environment_file_is_one_line(sweep: Path, tmp_path: Path, capsys) -> None:
    out = _interrupted(sweep, tmp_path, git_commit="not a commit")
    code, _, stderr = run_eval(capsys, *SWEEP, "--resume", "--out", str(out))
    assert code == 2 and len(stderr.splitlines()) == 1
    assert f"{out / 'environment.json'}: environment: 'git_commit' must be" in stderr


def test_another_cpu_needs_no_flag_but_is_listed(tmp_path: Path) -> None:
    here = current_environment()
    elsewhere = replace(here, cpu="Another CPU", cpu_count=128, platform="Linux-other")
    pin_environment(tmp_path, elsewhere, has_results=False, will_run=True)
    pinned = pin_environment(tmp_path, here, has_results=True, will_run=True)
    assert pinned.environments == (elsewhere, here) == read_environments(tmp_path)
    assert pinned.note and "another platform or CPU" in pinned.note
    assert pin_environment(tmp_path, here, has_results=True, will_run=True).note is None  # nothing new


def test_a_refused_change_writes_nothing_and_an_allowed_one_without_episodes_adds_nothing(tmp_path: Path) -> None:
    here = current_environment()
    older = replace(here, numpy="1.0.0", python="3.10.0")
    pin_environment(tmp_path, older, has_results=False, will_run=True)
    with pytest.raises(InputError, match=r"was run with Python 3\.10\.0, numpy 1\.0\.0, this environment has Python "):
        pin_environment(tmp_path, here, has_results=True, will_run=True)
    assert pin_environment(tmp_path, here, has_results=True, will_run=False, allow_change=True).environments == (older,)
    assert read_environments(tmp_path) == (older,)
