"""Scene events: the physical changes between two world states, as data that can be replayed.

A scene-change stage (close a gripper, attach, release, fixture, slices appear) edits the world
state; the solution records *what changed* as events, so a replay from the start state (the
dense re-validation, later the executor) applies the same changes itself instead of trusting the
planner's intermediate states. Allowed contacts are not events: each motion records the contacts
that were allowed while it was checked.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from vilain_tamp.world.state import WorldState

__all__ = ["SceneEvent", "apply_events", "diff_states"]

EVENT_KINDS = ("gripper", "release", "detach", "vanish", "appear", "attach", "hold")


@dataclass(frozen=True)
class SceneEvent:
    """One change: `kind` in EVENT_KINDS, the object or robot it concerns, and its values."""

    kind: str
    name: str  # the object (the robot for "gripper")
    robot: str | None = None  # who attaches or holds it
    on: str | None = None  # what it stands on after "detach" or "appear"
    opening: float | None = None  # gripper opening (m) for "gripper"
    pose: tuple[float, ...] | None = None  # 16 numbers, row-major world pose, for "appear"

    def to_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = {"kind": self.kind, "name": self.name}
        for key in ("robot", "on", "opening"):
            value = getattr(self, key)
            if value is not None:
                data[key] = round(value, 6) if isinstance(value, float) else value
        if self.pose is not None:
            data["pose"] = [round(v, 6) for v in self.pose]
        return data

    @staticmethod
    def from_dict(data: Any) -> "SceneEvent":
        """Read an event written by `to_dict`; ValueError says what is wrong (records are input too)."""
        if not isinstance(data, dict) or data.get("kind") not in EVENT_KINDS or not isinstance(data.get("name"), str):
            raise ValueError(f"a scene event needs a kind in {', '.join(EVENT_KINDS)} and a name, got {data!r:.80}")
        unknown = set(data) - {"kind", "name", "robot", "on", "opening", "pose"}
        if unknown:
            raise ValueError(f"scene event {data['kind']!r}: unknown fields {', '.join(sorted(unknown))}")
        for key in ("robot", "on"):
            if data.get(key) is not None and not isinstance(data[key], str):
                raise ValueError(f"scene event {data['kind']!r}: '{key}' must be a name")
        opening = data.get("opening")
        if opening is not None and (isinstance(opening, bool) or not isinstance(opening, (int, float))):
            raise ValueError(f"scene event {data['kind']!r}: 'opening' must be a number")
        pose = data.get("pose")
        if pose is not None:
            if not isinstance(pose, list) or len(pose) != 16 or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in pose):
                raise ValueError(f"scene event {data['kind']!r}: 'pose' must be 16 numbers")
            pose = tuple(float(v) for v in pose)
        return SceneEvent(data["kind"], data["name"], data.get("robot"), data.get("on"),
                          None if opening is None else float(opening), pose)

    def text(self) -> str:
        if self.kind == "gripper":
            return f"{self.name} gripper to {1000 * (self.opening or 0.0):.0f} mm"
        if self.kind in ("attach", "hold"):
            return f"{self.robot} {'grasps' if self.kind == 'attach' else 'holds down'} {self.name}"
        if self.kind in ("detach", "appear"):
            return f"{self.name} {'released' if self.kind == 'detach' else 'appears'} on {self.on}"
        return f"{self.name} {'let go' if self.kind == 'release' else 'disappears'}"


def diff_states(before: WorldState, after: WorldState) -> tuple[SceneEvent, ...]:
    """The events that turn `before` into `after` (arm joints aside), in an order that replays.

    Order: grippers, releases of holds, detaches, removals, appearances, attaches, new holds.
    """
    events: list[SceneEvent] = []
    for robot in sorted(after.grippers):
        if abs(after.grippers[robot] - before.grippers[robot]) > 1e-9:
            events.append(SceneEvent("gripper", robot, opening=float(after.grippers[robot])))
    for name in sorted(before.fixtured):
        if after.fixtured.get(name) != before.fixtured[name]:
            events.append(SceneEvent("release", name))
    for name in sorted(before.attachments):
        handed_over = name in after.attachments and after.attachments[name].robot != before.attachments[name].robot
        if name in after.present and (name not in after.attachments or handed_over):
            events.append(SceneEvent("detach", name, on=after.support_of(name)))
    for name in sorted(before.present - after.present):
        events.append(SceneEvent("vanish", name))
    for name in sorted(after.present - before.present):
        pose = tuple(float(v) for v in np.asarray(after.poses[name]).reshape(-1)) if name in after.poses else None
        events.append(SceneEvent("appear", name, on=after.support_of(name), pose=pose))
    for name in sorted(after.attachments):
        if before.attachments.get(name) is None or before.attachments[name].robot != after.attachments[name].robot:
            events.append(SceneEvent("attach", name, robot=after.attachments[name].robot))
    for name in sorted(after.fixtured):
        if before.fixtured.get(name) != after.fixtured[name]:
            events.append(SceneEvent("hold", name, robot=after.fixtured[name]))
    return tuple(events)


def apply_events(state: WorldState, events: Sequence[SceneEvent]) -> WorldState:
    """Replay events on `state`; an event that does not fit the state raises ValueError or KeyError."""
    for event in events:
        if event.kind == "gripper":
            state = state.with_gripper(event.name, float(event.opening or 0.0))
        elif event.kind == "release":
            state = state.release_hold(event.name)
        elif event.kind == "detach":
            state = state.detach(event.name, on=event.on)
        elif event.kind == "vanish":
            state = state.remove_object(event.name)
        elif event.kind == "appear":
            if event.pose is None:
                raise ValueError(f"appear event of {event.name!r} has no pose")
            state = state.add_object(event.name, np.array(event.pose, dtype=float).reshape(4, 4), on=event.on)
        elif event.kind == "attach":
            state = state.attach(event.name, str(event.robot))
        elif event.kind == "hold":
            state = state.hold_down(event.name, str(event.robot))
        else:
            raise ValueError(f"unknown scene event {event.kind!r}")
    return state
