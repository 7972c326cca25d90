"""The task-constructor core: interface states, solutions, stages.

A stage maps an interface state to a lazy stream of outcomes (the states it can reach, with
the trajectory pieces that get there). Streams are Python generators, so a container that
pulls a second outcome from an earlier stage *is* backtracking. Every stage keeps the
outcomes it produced and the failures it met, so the whole tree can be inspected after
planning (MoveIt Task Constructor keeps this in a GUI; here it is plain data).

Stage roles follow MTC: generators create new candidate goals (grasp poses), propagators
compute a state forward from the previous one or backward from a goal carried in the
properties (the pre-grasp of an approach), connectors join the current arm configuration to
a goal configuration (transit).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any, Callable, Generator, Iterator, Mapping, Protocol

import numpy as np

from vilain_tamp.contract.budgets import COLLISION_QUERIES, STAGE_ATTEMPTS, WALL_CLOCK_LIMIT
from vilain_tamp.contract.failures import Failure, FailureKind, Phase, wall_hit


class BudgetExceeded(Exception):
    """Raised inside the search when a budget is spent; `reason` says which one."""

    reason = STAGE_ATTEMPTS

    def __init__(self, message: str, reason: str | None = None) -> None:
        super().__init__(message)
        if reason is not None:
            self.reason = reason


class WallClockLimit(BudgetExceeded):
    """The outer wall-clock safety limit was reached: the search stopped where the clock said,
    so what it found so far depends on the machine (the result says so)."""

    reason = WALL_CLOCK_LIMIT


@dataclass
class SearchContext:
    """What every stage may consult while planning: the budgets and a seeded RNG.

    The budgets that decide the search are counted: stage attempts (`spend`) and collision
    queries, read from `meter` (the collision checker's count; `max_queries` of them from the
    count at creation), so the same inputs and seed give the same search on a quiet or a loaded
    machine. `deadline` (time.monotonic) is only the outer safety limit: past it the search stops
    with `WallClockLimit`.
    """

    deadline: float
    max_attempts: int
    rng: np.random.Generator
    attempts: int = 0
    max_queries: int | None = None
    meter: Callable[[], int] | None = None
    queries_at_start: int = 0
    wall_clock_limit_s: float = float("inf")
    #: transits yield a pending connect instead of planning (set by the plan's `Task`, which
    #: resolves them once every end of the plan is known; see `PendingConnect`)
    defer_connects: bool = False

    @staticmethod
    def create(wall_clock_limit_s: float, max_attempts: int, seed: int, *, max_queries: int | None = None,
               meter: Callable[[], int] | None = None) -> "SearchContext":
        return SearchContext(
            deadline=time.monotonic() + wall_clock_limit_s,
            max_attempts=max_attempts,
            rng=np.random.default_rng(seed),
            max_queries=max_queries if meter is not None else None,
            meter=meter,
            queries_at_start=meter() if meter is not None else 0,
            wall_clock_limit_s=wall_clock_limit_s,
        )

    def spend(self) -> None:
        """Count one stage attempt; abort the search when a budget is gone."""
        self.attempts += 1
        if self.attempts > self.max_attempts:
            raise BudgetExceeded(f"attempt limit of {self.max_attempts} stage attempts reached", STAGE_ATTEMPTS)
        if self.queries_left() == 0:
            raise BudgetExceeded(f"collision query limit of {self.max_queries} queries reached", COLLISION_QUERIES)
        self.check_clock()

    def queries(self) -> int:
        """Collision queries made since the search began (0 without a meter)."""
        return self.meter() - self.queries_at_start if self.meter is not None else 0

    def queries_left(self) -> int | None:
        """Collision queries the search may still make; None when they are not budgeted."""
        if self.max_queries is None:
            return None
        return max(0, self.max_queries - self.queries())

    def past_deadline(self) -> bool:
        return time.monotonic() > self.deadline

    def check_clock(self) -> None:
        """Raise `WallClockLimit` once the outer safety limit has passed."""
        if self.past_deadline():
            raise WallClockLimit(f"the wall-clock safety limit of {self.wall_clock_limit_s:g} s was reached")


@dataclass(frozen=True)
class InterfaceState:
    """A state between stages: the planning scene (a `WorldState`) plus named properties."""

    world: Any
    properties: Mapping[str, Any] = field(default_factory=dict)

    def with_world(self, world: Any) -> "InterfaceState":
        return replace(self, world=world)

    def with_properties(self, **updates: Any) -> "InterfaceState":
        merged = dict(self.properties)
        merged.update(updates)
        return replace(self, properties=merged)

    def prop(self, name: str) -> Any:
        try:
            return self.properties[name]
        except KeyError:  # a wiring bug in a container, not bad input
            raise KeyError(f"interface state has no property {name!r}") from None


@dataclass(frozen=True)
class Segment:
    """One piece of motion: the waypoints of one arm, a learned skill, or a scene change.

    `waypoints` are joint vectors of `robot`; the other arm stands still meanwhile. `allowed`
    is the contact set the stage checked them with, beyond what supports and grasps imply
    (scoped to the stage, as in MTC); `events` the physical changes of a scene-change stage
    (world/events.py). Both are recorded so the solution can be replayed and re-checked. `step`
    is the plan position (from 1) of the action the segment realises, set by its action container
    (motion/containers.py), so that no reader has to find the action in the stage path's names.
    """

    stage_path: tuple[str, ...]
    kind: str  # "transit", "cartesian", "skill", "gripper", "scene"
    robot: str | None
    waypoints: tuple[np.ndarray, ...] = ()
    comment: str = ""
    #: the planning scene the waypoints were checked in (the moving arm's joints aside);
    #: kept in memory for re-checking and execution, not serialised.
    context: Any = field(default=None, compare=False, repr=False)
    allowed: tuple[tuple[str, str], ...] = ()
    events: tuple[Any, ...] = ()
    step: int | None = field(default=None, compare=False)

    def to_dict(self) -> dict[str, Any]:
        return {
            "stage": "/".join(self.stage_path),
            "kind": self.kind,
            "robot": self.robot,
            "waypoints": [[round(float(v), 6) for v in q] for q in self.waypoints],
            "comment": self.comment,
            "allowed": [list(pair) for pair in self.allowed],
            "events": [event.to_dict() for event in self.events],
        }

    @staticmethod
    def from_dict(data: Any) -> "Segment":
        """Read a segment written by `to_dict` (no planning context); ValueError names the problem."""
        from vilain_tamp.world.events import SceneEvent

        if not isinstance(data, dict) or not isinstance(data.get("stage"), str) or not isinstance(data.get("kind"), str):
            raise ValueError("a segment needs a 'stage' path and a 'kind'")
        robot = data.get("robot")
        if robot is not None and not isinstance(robot, str):
            raise ValueError("segment 'robot' must be a name or null")
        waypoints = []
        for q in data.get("waypoints") or []:
            if not isinstance(q, list) or len(q) != 6 or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in q):
                raise ValueError("each segment waypoint must be six numbers")
            waypoints.append(np.array(q, dtype=float))
        allowed = []
        for pair in data.get("allowed") or []:
            if not isinstance(pair, list) or len(pair) != 2 or not all(isinstance(v, str) for v in pair):
                raise ValueError("each allowed contact must be two names")
            allowed.append((pair[0], pair[1]))
        events = tuple(SceneEvent.from_dict(e) for e in data.get("events") or [])
        return Segment(tuple(data["stage"].split("/")), data["kind"], robot, tuple(waypoints),
                       str(data.get("comment", "")), allowed=tuple(allowed), events=events)


class Connector(Protocol):
    """A stage that can plan a transit later, from the start state it was asked to extend."""

    def connect(self, start: InterfaceState, ctx: SearchContext) -> "Outcome | None":
        """Plan the transit from `start` as the stage would have when expanded (failures recorded
        on its planners); None when no planner finds a path."""


@dataclass(eq=False)
class Connect:
    """One transit still to plan: its stage and the start state it was asked to extend.

    The answer is kept once planned (`resolve`), so an outcome shared by many later candidates
    (a prefix of the plan) has its transit planned once; `failed` says a planned one found no path."""

    stage: Connector
    start: InterfaceState
    planned: "Outcome | None" = None
    failed: bool = False

    def resolve(self, ctx: SearchContext) -> "Outcome | None":
        if self.planned is None and not self.failed:
            self.planned = self.stage.connect(self.start, ctx)
            self.failed = self.planned is None
        return self.planned


@dataclass(frozen=True)
class PendingConnect:
    """A placeholder in an outcome's motion: the transit `connect` goes after the first
    `position` segments of the outcome. `step` is the plan position of its action (set by the
    action container, as on segments), `owner` the index of that action in the task (set by the
    task when it joins the action's outcome)."""

    connect: Connect
    position: int = 0
    step: int | None = None
    owner: int | None = None


@dataclass(frozen=True)
class Outcome:
    """A solution of a stage for one input state: where it ends, how it gets there, its cost.

    `pending` are transits not planned yet (`PendingConnect`): the state already has the arm at
    each one's goal, and the segments leave a place for its path."""

    state: InterfaceState
    segments: tuple[Segment, ...] = ()
    cost: float = 0.0
    pending: tuple[PendingConnect, ...] = ()


def join(first: Outcome, then: Outcome) -> Outcome:
    """`then` continuing `first`: the state where `then` ends, both motions in order (the later
    one's pending transits placed after the earlier one's segments), the costs added."""
    moved = tuple(replace(p, position=p.position + len(first.segments)) for p in then.pending)
    return Outcome(then.state, first.segments + then.segments, first.cost + then.cost, first.pending + moved)


class Stage:
    """Base class: `expand(state, ctx)` yields outcomes and records failures.

    Subclasses implement `_expand`. Bookkeeping (attempt counting, solution and failure
    records) lives here so every stage is inspectable the same way. `phase` is the part of its
    action the stage belongs to (set where the action's stages are built, motion/action_phases.py;
    a stage without one is in its parent's), and every failure it records carries it; a stage
    with a `world` (a motion/world_view.py MotionWorld) also names its failures' colliding bodies
    in symbols.
    """

    type_name = "Stage"
    phase: Phase | None = None
    world: Any = None

    def __init__(self, name: str) -> None:
        self.name = name
        self.parent: Stage | None = None
        self.solutions: list[Outcome] = []
        self.failures: list[Failure] = []
        self.calls = 0

    # -- tree -------------------------------------------------------------------------
    @property
    def path(self) -> tuple[str, ...]:
        names: list[str] = []
        stage: Stage | None = self
        while stage is not None:
            names.append(stage.name)
            stage = stage.parent
        return tuple(reversed(names))

    @property
    def children(self) -> tuple["Stage", ...]:
        return ()

    def walk(self) -> Iterator["Stage"]:
        yield self
        for child in self.children:
            yield from child.walk()

    # -- planning ---------------------------------------------------------------------
    def expand(self, state: InterfaceState, ctx: SearchContext) -> Generator[Outcome, None, None]:
        self.calls += 1
        ctx.spend()
        for outcome in self._expand(state, ctx):
            self.solutions.append(outcome)
            yield outcome

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        raise NotImplementedError

    @property
    def action_phase(self) -> Phase | None:
        """The phase of this stage: its own, else its nearest ancestor's."""
        stage: Stage | None = self
        while stage is not None:
            if stage.phase is not None:
                return stage.phase
            stage = stage.parent
        return None

    def fail(self, kind: FailureKind | str, comment: str, **fields: Any) -> None:
        """Record one failed attempt of this stage (with its phase, and its first colliding pair
        and the location whose wall that pair touches in symbols, when the stage has a world).
        `kind` may be given by its name ("no_ik"); a name that is no FailureKind is a ValueError."""
        fields.setdefault("phase", self.action_phase)
        pairs = fields.get("collisions") or ()
        if pairs and "parts" not in fields and self.world is not None:
            fields["parts"] = self.world.parts(pairs[0])
            fields.setdefault("location", wall_hit(fields["parts"]))
        self.failures.append(
            Failure(stage_path=self.path, kind=FailureKind(kind), comment=comment, stage_type=self.type_name, **fields)
        )

    def reset(self) -> None:
        for stage in self.walk():
            stage.solutions.clear()
            stage.failures.clear()
            stage.calls = 0

    def __repr__(self) -> str:
        return f"{self.type_name}({self.name!r})"


class FunctionStage(Stage):
    """A stage from a plain callable `fn(stage, state, ctx) -> iterable of Outcome`.

    The callable reports failures through `stage.fail(...)`. Handy for small stages and tests.
    """

    def __init__(self, name: str, fn: Any, type_name: str = "FunctionStage") -> None:
        super().__init__(name)
        self._fn = fn
        self.type_name = type_name

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        yield from self._fn(self, state, ctx)
