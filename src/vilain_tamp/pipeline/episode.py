"""Episode records: everything one run of Algorithm 1 did, as plain data written to JSON.

An episode record holds the inputs (instruction, scene, settings), every attempt's problem,
plan, feedback and timings, and the verdict. It is enough to replay the episode: the same
inputs and seed give the same record (up to wall times). The verified solution's trajectories
go to a sidecar file the record names (`trajectories_file`, pipeline/solution.py), so a stored
episode can be executed without planning its motions again. Every record names the environment
it was made in (`environment`, contract/environment.py); one read from a file written before
records did has None there: unknown.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from vilain_tamp.contract.environment import EnvironmentFingerprint
from vilain_tamp.contract.environment_probe import current_environment

RECORD_VERSION = 1


@dataclass(frozen=True)
class EpisodeSpec:
    """The inputs of one episode. `ground_truth` is only used to judge, never shown."""

    instruction: str
    scene: Any  # vilain_tamp.world.scene.Scene
    ground_truth: Any | None = None  # vilain_tamp.symbolic.problem.Problem
    robots: tuple[str, ...] | None = None
    task: str | None = None
    problem_id: int | None = None
    scene_source: str | None = None  # where the scene came from (path or benchmark id)
    #: the scene TAMP plans on when poses are perceived (a tamp.perceived_scene.PerceivedScene);
    #: None: the true scene's poses. `scene` stays the truth, for the interpreter and judging
    planning: Any | None = None


@dataclass
class Attempt:
    """One TAMP call: the problem it was given (or the plan, for the baseline) and what came back."""

    index: int  # 0 = the initial interpretation, k = the k-th corrective revision
    problem_text: str
    plan: list[str]
    success: bool
    feedback: dict[str, Any] | None
    notes: list[str] = field(default_factory=list)
    interpreter_error: str | None = None
    model_calls: list[dict[str, Any]] = field(default_factory=list)
    time: dict[str, float] = field(default_factory=dict)
    stats: dict[str, Any] = field(default_factory=dict)


@dataclass
class EpisodeRecord:
    """The whole episode."""

    instruction: str
    interpreter: str
    method: str  # "vilain-tamp" (problem generation + TAMP) or "baseline" (VLM-as-a-planner)
    max_cp: int
    seed: int
    success: bool  # a verified plan was found AND it reaches the ground-truth goal
    plan_found: bool  # a symbolically complete, collision-free plan was found
    goal_reached_on_ground_truth: bool | None  # None when there is no ground truth
    plan: list[str]
    attempts: list[Attempt]
    tp_attempts: int
    mp_attempts: int
    time: dict[str, float]
    task: str | None = None
    problem_id: int | None = None
    robots: list[str] | None = None
    scene_source: str | None = None
    scene: dict[str, Any] | None = None
    ground_truth_check: dict[str, Any] | None = None
    problem_quality: dict[str, Any] | None = None
    failure_mode: str | None = None
    error: str | None = None  # an input or model error that ended the episode early
    model_usage: dict[str, Any] | None = None  # calls, tokens and latency totals of model calls
    #: why corrective planning stopped before its budget: {"kind": "no_progress" | "infeasible", "message", ...}
    stop: dict[str, Any] | None = None
    #: the sidecar file (beside this record) holding the verified solution's trajectories, or null
    trajectories_file: str | None = None
    #: the environment of the process that made the record (None: read from a record without one)
    environment: EnvironmentFingerprint | None = field(default_factory=current_environment)
    #: how the interpreter read the instruction, against the ground truth: "right" (its first problem's
    #: goal is the ground truth's), "wrong" (another goal was accepted: a misread), "refused" (it could
    #: not read the instruction); null without a ground truth or a first problem (pipeline/reading.py)
    instruction_read: str | None = None
    version: int = RECORD_VERSION
    #: the verified solution's trajectories document (pipeline/solution.py), in memory only: `write`
    #: puts it in the sidecar file and names that file in `trajectories_file`
    solution: ClassVar[dict[str, Any] | None] = None

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["environment"] = self.environment.to_dict() if self.environment is not None else None
        return data

    @staticmethod
    def from_dict(data: dict[str, Any]) -> "EpisodeRecord":
        """A record from its JSON form; a malformed `environment` is a ValueError naming the field."""
        fields = dict(data)
        fields["attempts"] = [Attempt(**a) for a in data.get("attempts", [])]
        environment = data.get("environment")  # absent in records written before it existed: unknown
        fields["environment"] = EnvironmentFingerprint.from_dict(environment) if environment is not None else None
        return EpisodeRecord(**fields)

    def write(self, path: str | Path) -> Path:
        """Write the record as JSON, and first its trajectories beside it when it holds a solution."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        if self.solution is not None:
            from vilain_tamp.pipeline.solution import sidecar_name

            name = sidecar_name(path)
            side = path.parent / (name + ".tmp")
            side.write_text(json.dumps(self.solution) + "\n", encoding="utf-8")
            side.replace(path.parent / name)
            self.trajectories_file = name
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(self.to_dict(), indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
        tmp.replace(path)
        return path

    @staticmethod
    def read(path: str | Path) -> "EpisodeRecord":
        return EpisodeRecord.from_dict(json.loads(Path(path).read_text(encoding="utf-8")))
