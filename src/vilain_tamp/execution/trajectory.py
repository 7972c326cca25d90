"""A verified solution as an executable programme: per plan action, its stages in order.

`TampResult.trajectories` is one flat list of `motion.core.Segment`s; each says the plan position
of its action (`Segment.step`). Here they are grouped per action and turned into stages an
executor can run:

- `move`: an arm's joint path (transit or Cartesian), to be timed and tracked;
- `skill`: a learned skill as a black box: its start and end configurations and TCP poses;
- `gripper`: a gripper command (opening, m) with the attach / detach / hold / release events the
  planner recorded with it;
- `events`: other scene changes (the food that becomes slices).
Segments that only change the allowed-contact bookkeeping carry nothing to execute and are
dropped. Each action also gets the world state the plan expects before and after it (the
planner's own states where the segments carry them, else replayed from the events).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from vilain_tamp.motion.core import Segment
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.world.events import SceneEvent, apply_events
from vilain_tamp.world.state import WorldState

__all__ = ["ExecStage", "ActionProgram", "action_programs", "expected_states"]


@dataclass(frozen=True)
class ExecStage:
    """One executable piece of an action."""

    kind: str  # "move", "skill", "gripper", "events"
    name: str  # the stage's name in the task tree (the last part of its path)
    robot: str | None
    path: tuple[np.ndarray, ...] = ()  # joint waypoints ("move", "skill")
    opening: float | None = None  # gripper command (m between the pads)
    events: tuple[SceneEvent, ...] = ()
    start_tcp: np.ndarray | None = None  # "skill": object-centric start and end poses (world)
    end_tcp: np.ndarray | None = None

    @property
    def arm(self) -> str:
        """The robot that runs the stage: a move, a skill and a gripper command each have one."""
        if self.robot is None:
            raise ValueError(f"{self.kind} stage {self.name} names no robot")
        return self.robot

    def describe(self) -> str:
        if self.kind == "move":
            return f"{self.robot} {self.name} ({len(self.path)} waypoints)"
        if self.kind == "gripper":
            return f"{self.robot} gripper to {1000 * (self.opening or 0.0):.0f} mm"
        if self.kind == "skill":
            return f"{self.robot} skill {self.name}"
        return "; ".join(event.text() for event in self.events)


@dataclass(frozen=True)
class ActionProgram:
    """The stages of one plan action and the world the plan expects around it."""

    position: int  # 1-based position in the executed plan
    step: PlanStep
    stages: tuple[ExecStage, ...]
    expected_before: WorldState
    expected_after: WorldState

    @property
    def robot(self) -> str:
        return self.step.args[0] if self.step.args else ""


def _stage(seg: Segment, fk: Callable[[str, np.ndarray], np.ndarray]) -> ExecStage | None:
    name = seg.stage_path[-1]
    if seg.kind in ("transit", "cartesian"):
        if len(seg.waypoints) < 1 or seg.robot is None:
            return None
        return ExecStage("move", name, seg.robot, tuple(np.array(q, float) for q in seg.waypoints))
    if seg.kind == "skill":
        if seg.robot is None:  # a segment read from a file may lack it
            raise ValueError(f"skill segment {'/'.join(seg.stage_path)} names no robot")
        path = tuple(np.array(q, float) for q in seg.waypoints)
        return ExecStage("skill", name, seg.robot, path, start_tcp=fk(seg.robot, path[0]),
                         end_tcp=fk(seg.robot, path[-1]))
    if seg.kind == "gripper":
        opening = next((e.opening for e in seg.events if e.kind == "gripper"), None)
        others = tuple(e for e in seg.events if e.kind != "gripper")
        if opening is None and not others:
            return None
        return ExecStage("gripper", name, seg.robot, opening=opening, events=others)
    if seg.events:
        return ExecStage("events", name, seg.robot, events=tuple(seg.events))
    return None


def expected_states(start: WorldState, segments: Sequence[Segment]) -> list[WorldState]:
    """The world after each segment: the planner's state where the segment carries it (with the
    moving arm at its last waypoint), else `start` replayed through the recorded events."""
    out = []
    state = start
    for seg in segments:
        if seg.context is not None:
            state = seg.context
        else:  # read from a file: replay its events and take exactly its recorded extra contacts
            state = _with_allowed(apply_events(state, seg.events) if seg.events else state, seg.allowed)
        if seg.waypoints and seg.robot is not None:
            state = state.with_joints(seg.robot, seg.waypoints[-1])
        out.append(state)
    return out


def _with_allowed(state: WorldState, pairs: Sequence[Sequence[str]]) -> WorldState:
    """`state` with exactly `pairs` as its extra allowed contacts (as the solution's replay does), so a
    replan from a belief built on it allows what the planner allowed there (fingers on a fixtured food)."""
    wanted = {frozenset((a, b)) for a, b in pairs}
    if wanted == set(state.allowed):
        return state
    for pair in list(state.allowed):
        if pair not in wanted:
            names = sorted(pair)
            state = state.without_allowed(names[0], names[-1])
    for a, b in pairs:
        if frozenset((a, b)) not in state.allowed:
            state = state.with_allowed(a, b)
    return state


def action_programs(steps: Sequence[PlanStep], segments: Sequence[Segment], start: WorldState,
                    first_position: int = 1) -> list[ActionProgram]:
    """Group `segments` per plan action (in plan order) and make each an `ActionProgram`.

    `first_position` numbers the actions when `steps` is the tail of a longer plan (a replan).
    A segment whose action does not follow the plan's order is a ValueError.
    """
    kinematics = start.model.kinematics

    def fk(robot: str, q: np.ndarray) -> np.ndarray:
        return kinematics(robot).fk(q)

    grouped: list[list[Segment]] = [[] for _ in steps]
    after: list[WorldState | None] = [None for _ in steps]
    states = expected_states(start, segments)
    position = 0
    for seg, state in zip(segments, states):
        if seg.step is None or not position < seg.step <= len(steps):
            raise ValueError(f"segment {'/'.join(seg.stage_path)} belongs to no remaining plan action")
        position = seg.step - 1
        grouped[position].append(seg)
        after[position] = state
    programs = []
    before = start
    for index, (step, segs) in enumerate(zip(steps, grouped)):
        planned = after[index]
        end = planned if planned is not None else before
        stages = tuple(s for s in (_stage(seg, fk) for seg in segs) if s is not None)
        programs.append(ActionProgram(first_position + index, step, stages, before, end))
        before = end
    return programs
