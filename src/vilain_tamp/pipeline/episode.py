"""Episode records: everything one run of Algorithm 1 did, as plain data written to JSON.

An episode record holds the inputs (instruction, scene, settings), every attempt's problem,
plan, feedback and timings, and the verdict. It is enough to replay the episode: the same
inputs and seed give the same record (up to wall times). The verified solution's trajectories
go to a sidecar file the record names (`trajectories_file`, pipeline/solution.py), so a stored
episode can be executed without planning its motions again. Every record names the environment
it was made in (`environment`, contract/environment.py); one read from a file written before
records did has None there: unknown.

In memory an attempt's feedback is a `Feedback`, its statistics a `Stats`, the record's stop a
`Stop` (contract/) and the shown image's source an `ImageSource` (perception/): `to_dict` and `from_dict` (with `write` and `read`) are the only places where
they are dicts, the file's JSON.
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Sequence

from vilain_tamp.contract.environment import EnvironmentFingerprint
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.contract.episode import EpisodeSpec
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.contract.stats import Stats, Times
from vilain_tamp.contract.stop import Stop
from vilain_tamp.perception.observation import ImageSource
from vilain_tamp.pipeline.model_usage import ModelUsage

RECORD_VERSION = 1

__all__ = ["RECORD_VERSION", "Attempt", "EpisodeRecord", "EpisodeSpec"]


@dataclass
class Attempt:
    """One TAMP call: the problem it was given (or the plan, for the baseline) and what came back.

    `time` holds the attempt's model, task-planning and motion-planning seconds; `stats` the TAMP
    call's counts (its planning times are the ones in `time`, and the JSON writes them there)."""

    index: int  # 0 = the initial interpretation, k = the k-th corrective revision
    problem_text: str
    plan: list[str]
    success: bool
    feedback: Feedback | None
    notes: list[str] = field(default_factory=list)
    interpreter_error: str | None = None
    model_calls: list[dict[str, Any]] = field(default_factory=list)
    time: Times = field(default_factory=Times)
    stats: Stats = field(default_factory=Stats)

    def to_dict(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "problem_text": self.problem_text,
            "plan": list(self.plan),
            "success": self.success,
            "feedback": self.feedback.to_dict() if self.feedback is not None else None,
            "notes": list(self.notes),
            "interpreter_error": self.interpreter_error,
            "model_calls": copy.deepcopy(self.model_calls),
            "time": self.time.to_dict(),
            "stats": self.stats.to_dict(times=False),
        }

    @staticmethod
    def from_dict(data: dict[str, Any], where: str = "attempt") -> "Attempt":
        """An attempt from its JSON form (its stats get the planning times of its `time`); `where`
        names it in its record for the errors of its feedback."""
        fields_ = dict(data)
        feedback = data.get("feedback")
        fields_["feedback"] = Feedback.from_dict(feedback, f"{where}.feedback") if feedback is not None else None
        fields_["time"] = times = Times.from_dict(data.get("time") or {}, f"{where}.time")
        fields_["stats"] = Stats.from_dict({**(data.get("stats") or {}), "task_planning_s": times.task_planning_s,
                                            "motion_planning_s": times.motion_planning_s}, f"{where}.stats")
        return Attempt(**fields_)

    @classmethod
    def unplanned(cls, index: int, feedback: Feedback, error: str, *,
                  model_calls: Sequence[dict[str, Any]] = (), model_s: float = 0.0) -> "Attempt":
        """An attempt that never reached the planner: no problem or plan, only why (`feedback`,
        `error`) and what the proposer spent on the way."""
        return cls(index=index, problem_text="", plan=[], success=False, feedback=feedback, interpreter_error=error,
                   model_calls=list(model_calls),
                   time=Times(model_s=round(model_s, 6)),
                   stats=Stats())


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
    time: Times
    task: str | None = None
    problem_id: int | None = None
    robots: list[str] | None = None
    scene_source: str | None = None
    scene: dict[str, Any] | None = None
    ground_truth_check: dict[str, Any] | None = None
    problem_quality: dict[str, Any] | None = None
    failure_mode: str | None = None
    error: str | None = None  # an input or model error that ended the episode early
    model_usage: ModelUsage | None = None  # the models asked, how, and their calls' totals (None: no model)
    #: where the image the model was shown came from (perception/observation.py; chosen by
    #: pipeline/observation_image.py): photo or render, file, sha256, sizes, why it was resized; None without a model
    observation: ImageSource | None = None
    #: why corrective planning stopped before its budget (None: it did not stop early)
    stop: Stop | None = None
    #: the sidecar file (beside this record) holding the verified solution's trajectories, or null
    trajectories_file: str | None = None
    #: the environment of the process that made the record (None: read from a record without one)
    environment: EnvironmentFingerprint | None = field(default_factory=current_environment)
    #: how the interpreter read the instruction, against the ground truth: "right" (its first problem's
    #: goal is the ground truth's), "wrong" (another goal was accepted: a misread), "refused" (it could
    #: not read the instruction); null without a ground truth or a first problem (pipeline/reading.py)
    instruction_read: str | None = None
    #: how corrective planning ran (pipeline/protocol.py): "paper" (Algorithm 1 as written) or "robust"
    #: (answers re-asked inside a stage, early stops; records from before protocols existed ran it)
    protocol: str = "robust"
    #: where the problem Algorithm 1 started from came from, when it was given instead of interpreted
    #: (a file, or a benchmark problem's recorded failure); null: ViLaIn-INITIAL wrote it
    initial_problem: str | None = None
    #: the benchmark problems shown to the model as in-context examples, in order (`--icl`, `--icl-source`)
    icl_examples: list[str] = field(default_factory=list)
    version: int = RECORD_VERSION
    #: the verified solution's trajectories document (pipeline/solution.py), in memory only (not
    #: part of the JSON): `write` puts it in the sidecar file and names that file in `trajectories_file`
    solution: dict[str, Any] | None = field(default=None, repr=False, compare=False, metadata={"json": False})

    @classmethod
    def from_attempts(cls, spec: EpisodeSpec, attempts: list[Attempt], *, interpreter: str, method: str, max_cp: int,
                      seed: int, failure_mode: str | None, plan: Sequence[str] | None = None,
                      goal_reached: bool | None = None, total_s: float = 0.0, scene: dict[str, Any] | None = None,
                      ground_truth_check: dict[str, Any] | None = None, problem_quality: dict[str, Any] | None = None,
                      error: str | None = None, stop: Stop | None = None,
                      instruction_read: str | None = None, protocol: str = "robust",
                      initial_problem: str | None = None) -> "EpisodeRecord":
        """The record of an episode from its inputs and its attempts: the one place a record is made.

        `plan` is the verified plan (None: none was found); success is a verified plan that does not
        miss the ground-truth goal (`goal_reached`, None when there is no ground truth to judge by).
        #TP, #MP and the times are summed from the attempts; `total_s` is the episode's wall time."""
        plan_found = plan is not None

        return cls(
            instruction=spec.instruction,
            interpreter=interpreter,
            method=method,
            max_cp=max_cp,
            seed=seed,
            success=plan_found and (goal_reached is not False),
            plan_found=plan_found,
            goal_reached_on_ground_truth=goal_reached,
            plan=list(plan) if plan is not None else [],
            attempts=attempts,
            tp_attempts=sum(a.stats.tp_attempts for a in attempts),
            mp_attempts=sum(a.stats.mp_attempts for a in attempts),
            time=Times.summed([a.time for a in attempts], total_s),
            task=spec.task,
            problem_id=spec.problem_id,
            robots=list(spec.robots) if spec.robots else None,
            scene_source=spec.scene_source,
            scene=scene,
            ground_truth_check=ground_truth_check,
            problem_quality=problem_quality,
            failure_mode=failure_mode,
            error=error,
            stop=stop,
            instruction_read=instruction_read,
            protocol=protocol,
            initial_problem=initial_problem,
        )

    def to_dict(self) -> dict[str, Any]:
        records = {"attempts": lambda: [attempt.to_dict() for attempt in self.attempts],
                   "stop": lambda: self.stop.to_dict() if self.stop is not None else None,
                   "time": self.time.to_dict,
                   "model_usage": lambda: self.model_usage.to_dict() if self.model_usage is not None else None,
                   "observation": lambda: self.observation.to_dict() if self.observation is not None else None,
                   "environment": lambda: self.environment.to_dict() if self.environment is not None else None}
        return {f.name: records[f.name]() if f.name in records else copy.deepcopy(getattr(self, f.name))
                for f in fields(self) if f.metadata.get("json", True)}

    @staticmethod
    def from_dict(data: dict[str, Any]) -> "EpisodeRecord":
        """A record from its JSON form; a malformed `environment` or `observation` is a ValueError naming the field."""
        fields_ = dict(data)
        fields_["attempts"] = [Attempt.from_dict(a, f"attempts[{i}]") for i, a in enumerate(data.get("attempts", []))]
        fields_["time"] = Times.from_dict(data.get("time") or {}, "time")
        usage = data.get("model_usage")
        fields_["model_usage"] = ModelUsage.from_dict(usage) if usage is not None else None
        fields_["stop"] = Stop.from_dict(data["stop"]) if data.get("stop") is not None else None
        observation = data.get("observation")  # absent in records written before models were shown images
        fields_["observation"] = ImageSource.from_dict(observation) if observation is not None else None
        environment = data.get("environment")  # absent in records written before it existed: unknown
        fields_["environment"] = EnvironmentFingerprint.from_dict(environment) if environment is not None else None
        return EpisodeRecord(**fields_)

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
