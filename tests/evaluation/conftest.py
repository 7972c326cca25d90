"""Helpers for the evaluation tests: hand-made records and result lines, and running `eval`.

No test here may reach a model endpoint: OPENAI_* variables are removed. Sweeps are real (real
Fast Downward, MuJoCo, OMPL, worker processes) but tiny: pick_and_place, two problems.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

from vilain_tamp.cli import main

os.environ.setdefault("MUJOCO_GL", "egl")

TIME_FIELDS = ("time_mean_s", "time_sd_s")


@pytest.fixture(autouse=True)
def _no_endpoints(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "HTTP_PROXY", "HTTPS_PROXY", "http_proxy", "https_proxy"):
        monkeypatch.delenv(name, raising=False)


def run_eval(capsys: pytest.CaptureFixture, *args: str) -> tuple[int, str, str]:
    """`vilain-tamp eval ARGS --no-progress`, in process; returns (exit code, stdout, stderr)."""
    try:
        code = main(["eval", *args, "--no-progress"])
    except SystemExit as exit:  # argparse's usage errors
        code = exit.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def summary_without_times(directory: Path) -> dict[str, Any]:
    """summary.json with the wall-time fields removed (they differ from run to run)."""
    data = json.loads((directory / "summary.json").read_text())
    for row in data["rows"]:
        for name in TIME_FIELDS:
            row.pop(name)
        if row.get("model_usage"):
            row["model_usage"].pop("latency_s", None)
    return data


def line(task: str = "pick_and_place", problem: int = 1, *, method: str = "vilain-tamp", interpreter: str = "rules",
         max_cp: int = 0, icl: int = 0, sample: int = 0, success: bool = True, plan_found: bool | None = None,
         failure_mode: str | None = None, tp: int = 1, mp: int = 1, total_s: float = 1.0,
         quality: dict | None = None, usage: dict | None = None, error: str | None = None,
         failure_kind: str | None = None) -> dict[str, Any]:
    """A results.jsonl line as the harness writes it."""
    return {
        "task": task, "problem": problem, "method": method, "interpreter": interpreter, "max_cp": max_cp,
        "icl": icl, "sample": sample, "seed": sample, "instruction": "Put the apple on the plate.", "paraphrase": 0,
        "success": success, "plan_found": success if plan_found is None else plan_found,
        "goal_reached_on_ground_truth": True if success else None, "tp_attempts": tp, "mp_attempts": mp,
        "attempts": 1, "plan_length": 2,
        "time": {"total_s": total_s, "model_s": 0.0, "task_planning_s": total_s / 2, "motion_planning_s": total_s / 2},
        "failure_mode": failure_mode, "problem_quality": quality, "model_usage": usage, "error": error,
        "episode": f"episodes/{task}-{problem:02d}.json", "failure_kind": failure_kind,
    }


def write_lines(path: Path, lines: list[dict[str, Any]]) -> Path:
    """Result lines as a sweep in this environment would have left them (its environment.json too,
    so that a resume of it is not refused as a change of environment)."""
    from vilain_tamp.contract.environment_probe import current_environment
    from vilain_tamp.evaluation.results_file import RESULTS_NAME
    from vilain_tamp.evaluation.sweep_environment import write_environments

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("".join(json.dumps(item) + "\n" for item in lines), encoding="utf-8")
    if path.name == RESULTS_NAME:
        write_environments(path.parent, (current_environment(),))
    return path
