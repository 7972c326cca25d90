"""What one execution did, as plain data (JSON via `ExecutionRecord.to_dict`), in the environment
of the process that ran it (contract/environment.py).

Same seed, same environment, same record -- except the wall-clock timings, which are the
machine's: the record's `wall_time_s` and `time` (where the wall time went), each replan's
`wall_s` and each observation's `wall_s`. Simulated times (`sim_time_s`, `sim_start`, `sim_time`,
`duration`) are part of the record proper.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from vilain_tamp.contract.environment import EnvironmentFingerprint
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.contract.feedback import Feedback
from vilain_tamp.execution.disturb import DisturbanceEvent
from vilain_tamp.execution.effects import ExecutionFailure
from vilain_tamp.perception.pose_reading import PoseReading

__all__ = ["StageRecord", "GraspRecord", "Deviation", "ReplanRecord", "ExecutionRecord"]


@dataclass
class StageRecord:
    """One executed stage: what, by whom, when (simulated s), how well tracked."""

    position: int
    action: str
    stage: str
    kind: str
    robot: str | None
    sim_start: float
    duration: float
    tracking_error_rad: float | None = None  # largest joint error while following the path
    start_jump_rad: float | None = None  # how far the arm stood from the path's first waypoint
    note: str = ""


@dataclass
class GraspRecord:
    """A grasp or fixture hold: did both fingers touch, did the weld assist engage, did it slip."""

    position: int
    robot: str
    name: str
    event: str  # "attach" (a grasp) or "hold" (a fixture)
    left_touch: bool
    right_touch: bool
    assist: bool  # the weld assist engaged (only ever with both fingers on the object)
    slip: bool = False
    sim_time: float = 0.0


@dataclass
class Deviation:
    """An object (or arm) observed away from where the plan expects it."""

    name: str
    expected: list[float]
    observed: list[float]
    distance_m: float
    yaw_rad: float | None = None


@dataclass
class ReplanRecord:
    """A replan of the rest of an (A) group from the observed state."""

    before_position: int
    positions: list[int]
    deviations: list[Deviation]
    success: bool
    wall_s: float  # wall-clock seconds the replan took (a timing)
    segments: int = 0
    feedback: Feedback | None = None


@dataclass
class ExecutionRecord:
    """The whole execution of one plan in physics."""

    plan: list[str]
    segments: list[str]  # the plan's segmentation, described
    adaptive: bool
    seed: int
    disturbances: dict[str, Any]
    success: bool = False  # every goal literal holds on the physical end state, no failure met
    goal: list[dict[str, Any]] = field(default_factory=list)  # each goal literal judged physically
    failures: list[ExecutionFailure] = field(default_factory=list)
    effect_checks: list[dict[str, Any]] = field(default_factory=list)
    replans: list[ReplanRecord] = field(default_factory=list)
    grasps: list[GraspRecord] = field(default_factory=list)
    stages: list[StageRecord] = field(default_factory=list)
    observations: list[PoseReading] = field(default_factory=list)
    disturbance_events: list[DisturbanceEvent] = field(default_factory=list)
    executed_positions: list[int] = field(default_factory=list)
    stopped_at: int | None = None  # the plan step execution halted at, if it halted
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0  # wall clock (a timing)
    time: dict[str, float] = field(default_factory=dict)  # where the wall time went (timings)
    video: str | None = None
    feedback: Feedback | None = None  # the first failure in the three feedback levels (feedback.py)
    environment: EnvironmentFingerprint = field(default_factory=current_environment)
    #: the world as last observed (a WorldState), for a task-level correction; not part of the JSON
    final_belief: Any = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict[str, Any]:
        belief, self.final_belief = self.final_belief, None  # asdict would copy the whole world state
        try:
            data = asdict(self)
        finally:
            self.final_belief = belief
        data.pop("final_belief")
        data["feedback"] = self.feedback.to_dict() if self.feedback is not None else None
        data["failures"] = [failure.to_dict() for failure in self.failures]
        for replan, written in zip(self.replans, data["replans"]):
            written["feedback"] = replan.feedback.to_dict() if replan.feedback is not None else None
        data["observations"] = [o.to_dict() for o in self.observations]
        data["environment"] = self.environment.to_dict()
        return data

    def perception_error(self) -> dict[str, float]:
        """Median and largest position error of the camera estimates (m)."""
        errors = sorted(e.error_m for o in self.observations for e in o.estimates.values())
        if not errors:
            return {"median_m": 0.0, "max_m": 0.0, "estimates": 0}
        return {"median_m": errors[len(errors) // 2], "max_m": errors[-1], "estimates": len(errors)}
