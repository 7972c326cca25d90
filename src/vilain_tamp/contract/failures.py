"""Failures, stored as data, in the problem's symbols.

Every stage records each failed attempt as a `Failure`; feedback text (for people and for the
language model) is rendered from these records and never parsed back. A failure says, besides
the stage and its kind, which part of its action failed (`phase`), what its colliding bodies are
in symbols (`parts`) and which location it concerns (`location`): the motion level, which knows
the stage tree and the world's bodies, writes them, so that no reader has to decode a stage or a
body name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from vilain_tamp.contract.measures import FitMeasure, Pose, StateMismatch, read_floats, read_pose, read_text

__all__ = ["FAILURE_KINDS", "PLACEMENT_KINDS", "STAGE_FAILURE_KINDS", "Failure", "FailureKind", "Part", "Parts", "Phase", "collision_comment",
           "wall_hit"]


class FailureKind(StrEnum):
    """What went wrong. A `str`, so records stay plain JSON.

    The first group are the kinds a motion stage records (`STAGE_FAILURE_KINDS`); the others are
    the reasons of feedback from elsewhere: execution in physics, grounding, the interpreter, the
    model endpoint."""

    NO_GRASP = "no_grasp"  # no grasp candidate could be generated for the object
    NO_PLACE_POSE = "no_place_pose"  # no free, stable pose inside the target location's region
    NO_IK = "no_ik"  # the pose is out of the arm's reach (no analytic IK solution)
    COLLISION = "collision"  # every IK solution / waypoint collides; `collisions` names the pairs
    CARTESIAN_INCOMPLETE = "cartesian_incomplete"  # a straight-line motion stopped part-way
    NO_PATH = "no_path"  # transit: neither interpolation nor RRT-Connect found a path
    SKILL_POSE_INFEASIBLE = "skill_pose_infeasible"  # a learned skill's start or end pose is unreachable or colliding
    UNKNOWN_OBJECT = "unknown_object"  # the action names something the scene does not have
    PRECONDITION = "precondition"  # the scene contradicts what the action needs (e.g. nothing grasped)
    STATE_MISMATCH = "state_mismatch"  # the step's arguments contradict the world (`mismatch`: object, expected, actual)
    DOES_NOT_FIT = "does_not_fit"  # (records from before physics judged placements) the outline fits nowhere
    # -- a place or serving judged in physics (motion/placement.py): where the released object ends
    SLIDES_OFF = "slides_off"  # it slides or tips off the location's edge onto the table
    RESTS_ON_RIM = "rests_on_rim"  # it rests on the rim (the top of the walls) of a bowl or tray
    FALLS_OUT = "falls_out"  # it falls out of a bowl or tray onto the table
    NOT_AT_REST = "not_at_rest"  # it does not come to rest on the location within the settle time
    NO_ROOM = "no_room"  # with what stands there already, it (or one of those) ends on the table
    VALIDATION = "validation"  # the dense replay of a finished solution found a violation (a planner bug)
    BUDGET = "budget"  # time or attempt budget ran out
    # -- the reasons of feedback that no stage records
    UNDECLARED_SKILL = "undeclared_skill"  # the plan uses a domain action no skill realises
    EFFECT_VIOLATED = "effect_violated"  # execution: an effect of the action does not hold in the observed world
    SKILL_END_NOT_REACHED = "skill_end_not_reached"  # execution: a learned skill halted before its end pose
    REPLAN_FAILED = "replan_failed"  # execution: the world deviated and no motion plan exists from what is observed
    UNREAD_INSTRUCTION = "unread_instruction"  # the interpreter could not read the instruction at all
    MODEL_UNAVAILABLE = "model_unavailable"  # the model endpoint could not be used


#: The kinds' values, in declaration order (for schemas and documentation).
FAILURE_KINDS: tuple[str, ...] = tuple(kind.value for kind in FailureKind)
#: The kinds of "the released object does not come to rest there": physics' causes, and the
#: outline rule's `does_not_fit` of older records.
PLACEMENT_KINDS: frozenset[FailureKind] = frozenset({
    FailureKind.DOES_NOT_FIT, FailureKind.SLIDES_OFF, FailureKind.RESTS_ON_RIM, FailureKind.FALLS_OUT,
    FailureKind.NOT_AT_REST, FailureKind.NO_ROOM})
#: The kinds a motion stage records (the others are reasons of feedback from other layers).
STAGE_FAILURE_KINDS: tuple[str, ...] = FAILURE_KINDS[:FAILURE_KINDS.index(FailureKind.BUDGET) + 1]


class Phase(StrEnum):
    """The part of an action a stage belongs to; the motion level sets it where it builds the stage
    tree (motion/action_phases.py), and every failure of the stage carries it."""

    CHECK = "check"  # the step's arguments, or whether the held object fits its target, before any motion
    GRASP = "grasp"  # choosing a grasp pose and its IK
    APPROACH = "approach"  # the transit to the pre-grasp pose and the straight approach of the object
    GRIP = "grip"  # closing the fingers on the object (taking it, or holding it down)
    LIFT = "lift"  # lifting the object off its support
    PLACE = "place"  # choosing a place pose and its IK
    LOWER = "lower"  # the transit to the pose above the place and the straight descent
    RELEASE = "release"  # letting go of the object
    RETREAT = "retreat"  # moving the hand away afterwards and opening it fully
    SKILL = "skill"  # a learned skill: its start and end poses, the transit to its start, its motion, its effect
    HOME = "home"  # returning the arm home

    @property
    def half(self) -> "Phase | None":
        """The half of a take-and-put-down this phase lies in: GRASP while taking the object (the
        grasp, the approach, the lift), PLACE while putting it down (the place pose, the descent,
        the release); None for the phases of neither (checks, gripping, retreat, skills, going home)."""
        return _HALVES.get(self)


_HALVES = {Phase.GRASP: Phase.GRASP, Phase.APPROACH: Phase.GRASP, Phase.LIFT: Phase.GRASP,
           Phase.PLACE: Phase.PLACE, Phase.LOWER: Phase.PLACE, Phase.RELEASE: Phase.PLACE}


@dataclass(frozen=True)
class Part:
    """What one body of a colliding pair is, in the problem's symbols (the world reads it off its model).

    A link of an arm has `robot`; an item (or a food's slices) has `item`, the item's own name; a
    location's support surface has `location`, and its walls or rim `location` with `wall`. A body
    that is none of these (the table, a fixture) has none."""

    robot: str | None = None
    item: str | None = None
    location: str | None = None
    wall: bool = False

    def to_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "item": self.item, "location": self.location, "wall": self.wall}

    @staticmethod
    def from_dict(data: dict[str, Any]) -> "Part":
        return Part(data.get("robot"), data.get("item"), data.get("location"), bool(data.get("wall", False)))


Parts = tuple[Part, Part]


def wall_hit(parts: Parts | None) -> str | None:
    """The location whose wall or rim one of the pair's bodies is, if one is."""
    return next((part.location for part in parts or () if part.wall), None)


def parts_to_json(parts: Parts | None) -> list[dict[str, Any]] | None:
    return [part.to_dict() for part in parts] if parts is not None else None


def parts_from_json(data: Any) -> Parts | None:
    if not isinstance(data, (list, tuple)) or len(data) != 2:
        return None
    return Part.from_dict(data[0]), Part.from_dict(data[1])


@dataclass(frozen=True)
class Failure:
    """One failed attempt of one stage. `kind` is checked: an unknown kind is a ValueError.

    `objects` are the symbols the stage acts on (a food's slices are the food); `parts` what the
    bodies of the first colliding pair are; `location` the location the failure concerns (the
    target that the object does not fit, the location whose wall a collision hit); `config` the
    arm's joint configuration of the moment (where it collided, where a straight move stopped);
    `moment` the index, in its feedback's `moments`, of the world its stage started from (stored
    for the stages the feedback's summary shows; None for the others).

    What the stage measured, for the layers that decide or draw by it: `fit` (why the object
    does not rest at its target), `mismatch` (what the world holds instead of what the step
    assumed), `target_tcp` (the pose no IK solution or straight move reached), `goal_q` (a
    transit's goal configuration), `world_shows` (what the world shows where the end state
    contradicts a goal literal). In JSON they are keys of `details`, as they always were
    (`world_shows` as `world`); `details` itself holds only free-form extras that nobody decides
    by (how far a straight move got, counts, the goal literal as text). A `details` given with one
    of those keys is read into its field (records and fixtures written before the fields)."""

    stage_path: tuple[str, ...]
    kind: FailureKind
    comment: str
    robot: str | None = None
    objects: tuple[str, ...] = ()
    collisions: tuple[tuple[str, str], ...] = ()
    stage_type: str = ""
    details: dict[str, Any] = field(default_factory=dict, compare=False, hash=False)
    phase: Phase | None = None
    parts: Parts | None = None
    location: str | None = None
    config: tuple[float, ...] | None = field(default=None, compare=False, hash=False)
    moment: int | None = field(default=None, compare=False, hash=False)
    fit: FitMeasure | None = field(default=None, compare=False, hash=False)
    mismatch: StateMismatch | None = field(default=None, compare=False, hash=False)
    target_tcp: Pose | None = field(default=None, compare=False, hash=False)
    goal_q: tuple[float, ...] | None = field(default=None, compare=False, hash=False)
    world_shows: str | None = field(default=None, compare=False, hash=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", FailureKind(self.kind))
        if any(key in self.details for key in MEASURED_KEYS):
            details, measured = _measured(self.details, self.objects, "failure.details")
            object.__setattr__(self, "details", details)
            for name, value in measured.items():
                if getattr(self, name) is None:
                    object.__setattr__(self, name, value)
        if self.phase is not None:
            object.__setattr__(self, "phase", Phase(self.phase))
        if self.config is not None:
            object.__setattr__(self, "config", tuple(float(v) for v in self.config))

    def to_dict(self) -> dict[str, Any]:
        """The record as plain JSON (the kind as its string value)."""
        return {
            "stage_path": list(self.stage_path),
            "stage_type": self.stage_type,
            "kind": self.kind.value,
            "robot": self.robot,
            "objects": list(self.objects),
            "collisions": [list(pair) for pair in self.collisions],
            "comment": self.comment,
            "details": {**self.details, **self._measures_as_details()},
            "phase": self.phase.value if self.phase is not None else None,
            "parts": parts_to_json(self.parts),
            "location": self.location,
            "config": list(self.config) if self.config is not None else None,
            **({"moment": self.moment} if self.moment is not None else {}),
        }

    @staticmethod
    def from_dict(data: dict[str, Any], where: str = "failure") -> "Failure":
        """The record `to_dict` wrote (ValueError for a kind that is not a FailureKind; `where`
        names the failure in the record for the error).

        A record written before failures had `config` kept the configuration in `details`, as
        `q` (the stages) or `config` (the replay); it is read into `config`. `moment` must be an
        index (whether it names a stored moment, the feedback checks)."""
        moment = data.get("moment")
        if moment is not None and (isinstance(moment, bool) or not isinstance(moment, int) or moment < 0):
            raise ValueError(f"{where}.moment: expected the index of a stored moment (a whole number >= 0), got {moment!r}")
        stored = data.get("details", {})
        if not isinstance(stored, dict):
            raise ValueError(f"{where}.details: expected an object, got {type(stored).__name__}")
        objects = tuple(data.get("objects", ()))
        details, measured = _measured(dict(stored), objects, f"{where}.details")
        config = data.get("config")
        if config is None:
            config = details.pop("q", None)
            config = details.pop("config", None) if config is None else config
        return Failure(
            stage_path=tuple(data["stage_path"]),
            kind=FailureKind(data["kind"]),
            comment=data.get("comment", ""),
            robot=data.get("robot"),
            objects=objects,
            collisions=tuple((str(pair[0]), str(pair[1])) for pair in data.get("collisions", ())),
            stage_type=data.get("stage_type", ""),
            details=details,
            phase=Phase(data["phase"]) if data.get("phase") else None,
            parts=parts_from_json(data.get("parts")),
            location=data.get("location"),
            config=tuple(config) if isinstance(config, (list, tuple)) else None,
            moment=moment,
            **measured,
        )

    def _measures_as_details(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.fit is not None:
            out.update(self.fit.to_details())
        if self.mismatch is not None:
            out.update(self.mismatch.to_details())
        if self.target_tcp is not None:
            out["target_tcp"] = [list(row) for row in self.target_tcp]
        if self.goal_q is not None:
            out["goal_q"] = list(self.goal_q)
        if self.world_shows is not None:
            out["world"] = self.world_shows
        return out


#: The keys of a failure's `details` that may be its measured fields (`world` is `world_shows`).
MEASURED_KEYS: frozenset[str] = frozenset({*FitMeasure.KEYS, *StateMismatch.KEYS, "target_tcp", "goal_q", "world"})


def _measured(details: dict[str, Any], objects: tuple[str, ...], where: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """`details` without its measured keys, and the fields they are (ValueError naming the key
    below `where` for a malformed one)."""
    measured: dict[str, Any] = {
        "fit": FitMeasure.from_details(details, where),
        "mismatch": StateMismatch.from_details(details, where, objects[0] if objects else None),
        "target_tcp": read_pose(details.get("target_tcp"), f"{where}.target_tcp"),
        "goal_q": read_floats(details.get("goal_q"), f"{where}.goal_q"),
        "world_shows": read_text(details.get("world"), f"{where}.world"),
    }
    read = {"target_tcp", "goal_q", "world", *(FitMeasure.KEYS if measured["fit"] else ()),
            *(StateMismatch.KEYS if measured["mismatch"] else ())}
    return {k: v for k, v in details.items() if k not in read}, measured


def collision_comment(pairs: tuple[tuple[str, str], ...]) -> str:
    """The MTC-style comment for a set of colliding pairs."""
    if not pairs:
        return "Collision"
    a, b = pairs[0]
    more = f" (and {len(pairs) - 1} more pair{'s' if len(pairs) > 2 else ''})" if len(pairs) > 1 else ""
    return f"Collision between '{a}' and '{b}'{more}"
