"""Containers: serial chains, alternatives and fallbacks of stages.

Search is depth-first over lazy outcome streams: a `Serial` container asks child i+1 to
extend each outcome of child i in turn, so when a later child finds nothing for one
outcome the earlier child is simply asked for its next one. Nested serials (a whole plan of
action containers) therefore backtrack across action boundaries for free.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Callable, Generator, Hashable, Iterator, Sequence

from vilain_tamp.contract.budgets import HOPELESS
from vilain_tamp.contract.failures import Failure
from vilain_tamp.motion.core import BudgetExceeded, Connect, InterfaceState, Outcome, SearchContext, Stage, join


class Container(Stage):
    """A stage made of child stages; subclasses decide how their outcomes combine."""

    type_name = "Container"

    def __init__(self, name: str, children: Sequence[Stage]) -> None:
        super().__init__(name)
        self._children = tuple(children)
        for child in self._children:
            child.parent = self

    @property
    def children(self) -> tuple[Stage, ...]:
        return self._children


class Serial(Container):
    """Children in order; each starts where the previous ended."""

    type_name = "SerialContainer"

    def __init__(self, name: str, children: Sequence[Stage], type_name: str | None = None) -> None:
        super().__init__(name, children)
        if type_name:
            self.type_name = type_name

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        yield from self._chain(0, Outcome(state), ctx)

    def _chain(self, index: int, sofar: Outcome, ctx: SearchContext) -> Iterator[Outcome]:
        if index == len(self._children):
            yield sofar
            return
        for step in self._children[index].expand(sofar.state, ctx):
            yield from self._chain(index + 1, join(sofar, step), ctx)


class Alternatives(Container):
    """Every child's outcomes, cheapest first (all children are run before yielding)."""

    type_name = "Alternatives"

    def __init__(self, name: str, children: Sequence[Stage], max_per_child: int = 4) -> None:
        super().__init__(name, children)
        self.max_per_child = max_per_child

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        found: list[tuple[float, int, Outcome]] = []
        for order, child in enumerate(self._children):
            for count, outcome in enumerate(child.expand(state, ctx)):
                found.append((outcome.cost, order * 1000 + count, outcome))
                if count + 1 >= self.max_per_child:
                    break
        found.sort(key=lambda item: (item[0], item[1]))
        for _, _, outcome in found:
            yield outcome


class Fallbacks(Container):
    """Children in order of preference: the next is asked only once the previous is exhausted.

    Unlike `Alternatives` nothing is computed ahead: a cheap first child (joint
    interpolation) is tried before an expensive second one (RRT-Connect).
    """

    type_name = "Fallbacks"

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        for child in self._children:
            yield from child.expand(state, ctx)


class Limit(Container):
    """At most `n` outcomes of one child: bounds how far the search backtracks into it."""

    type_name = "Limit"

    def __init__(self, name: str, child: Stage, n: int) -> None:
        super().__init__(name, [child])
        self.n = n

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        if self.n <= 0:
            return
        # stop right after the n-th outcome: asking the child for one more would run its next
        # (costly) alternative only to throw the answer away
        for count, outcome in enumerate(self._children[0].expand(state, ctx), 1):
            yield outcome
            if count >= self.n:
                return


@dataclass(frozen=True)
class StepRef:
    """One symbolic step as the motion level knows it: action name and arguments."""

    index: int  # 1-based position in the plan
    action: str
    args: tuple[str, ...]

    def text(self) -> str:
        return " ".join((self.action,) + self.args)


#: `signature(state)`: a hashable summary of a state, to recognise one seen before
Signature = Callable[[InterfaceState], Hashable]
#: `hopeless(state, failures)`: no earlier choice can change these failures of an action
Hopeless = Callable[[InterfaceState, Sequence[Failure]], bool]
#: `culprit(state, failures)`: the index of the earlier action these failures depend on, or None
Culprit = Callable[[InterfaceState, Sequence[Failure]], "int | None"]


class ActionContainer(Serial):
    """The serial container that realises one symbolic step, named `<action>_<index>`.

    Backtracking across actions can revisit the same situation many times, so each action
    remembers the input states for which it found nothing (`signature` makes a state
    hashable) and answers them at once; at most `max_calls` fresh attempts are made. When a
    failure cannot depend on earlier choices (`hopeless` says so, e.g. the target is simply out
    of the arm's reach where it has always stood), the whole search stops: backtracking into
    earlier actions could not help.
    """

    def __init__(self, step: StepRef, children: Sequence[Stage], type_name: str, *,
                 signature: Signature | None = None, hopeless: Hopeless | None = None, culprit: Culprit | None = None,
                 max_calls: int = 40) -> None:
        super().__init__(f"{step.action}_{step.index}", children, type_name=type_name)
        self.step = step
        self.signature = signature
        self.hopeless = hopeless
        self.culprit = culprit
        self.max_calls = max_calls
        self._dead: set[Hashable] = set()
        self.skipped = 0
        self.time_s = 0.0  # wall time spent inside this action (its own stages only)

    def reset(self) -> None:
        super().reset()
        self._dead.clear()
        self.skipped = 0
        self.time_s = 0.0

    def expand(self, state: InterfaceState, ctx: SearchContext) -> Generator[Outcome, None, None]:
        stream = super().expand(state, ctx)
        while True:
            began = time.perf_counter()
            try:
                outcome = next(stream)
            except StopIteration:
                self.time_s += time.perf_counter() - began
                return
            self.time_s += time.perf_counter() - began
            yield outcome

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        key = self.signature(state) if self.signature else None
        if self.calls - self.skipped > self.max_calls:
            # every later call would be skipped too, and each plan goes through this action: no
            # earlier choice can lead anywhere now, so the search ends here rather than have the
            # earlier actions make (and this one skip) every remaining candidate
            self.skipped += 1
            raise ActionExhausted(f"{self.name} has made its {self.max_calls} fresh attempts")
        if key is not None and key in self._dead:
            self.skipped += 1
            return
        before = {id(stage): len(stage.failures) for stage in self.walk()}
        produced = False
        for outcome in super()._expand(state, ctx):
            produced = True
            yield replace(outcome, segments=tuple(replace(s, step=self.step.index) for s in outcome.segments),
                          pending=tuple(replace(p, step=self.step.index) for p in outcome.pending))
        if produced:
            return
        if key is not None:
            self._dead.add(key)
        if self.hopeless is not None:
            fresh = [f for stage in self.walk() for f in stage.failures[before.get(id(stage), 0):]]
            if fresh and self.hopeless(state, fresh):
                raise HopelessFailure(f"{self.name} cannot succeed whatever the earlier actions chose")
        if self.culprit is not None:
            fresh = [f for stage in self.walk() for f in stage.failures[before.get(id(stage), 0):]]
            target = self.culprit(state, fresh) if fresh else None
            if target is not None:
                raise Backjump(target, f"{self.name} depends only on the choice of action {target + 1}")


class ActionExhausted(Exception):
    """The search has no way left: an action of the plan made all its fresh attempts (`max_calls`).

    Not a budget stop: the search ends as it would have once every earlier candidate had been
    skipped, with the same failures recorded, only without making those candidates."""


class HopelessFailure(BudgetExceeded):
    """The search stops: a failure that no earlier choice can change."""

    reason = HOPELESS


class Backjump(Exception):
    """Jump back to the action whose choice caused a failure, skipping the ones in between.

    Raised by an action whose failure depends on one earlier choice only (for example: the
    held object cannot be placed anywhere with the grasp it was picked with); `target` is the
    index of that earlier action in the task.
    """

    def __init__(self, target: int, reason: str) -> None:
        super().__init__(reason)
        self.target = target


class Task(Serial):
    """The top-level chain of action containers; it honours backjumps between its children.

    Transits are planned last (connect after both ends are known: MoveIt Task Constructor runs
    generators before the connectors between them). While the task searches, every transit
    yields a pending connect with the arm already at its goal (stages.Transit), so each action's
    ends (grasp and place poses, skill poses, IK, collisions, fit) are found and checked before
    any path between them is planned, and an end that fails costs no path planning. Once a
    candidate reaches the end of the plan its pending transits are planned in plan order, each in
    the start world it was asked to extend, exactly as the transit would have planned it. One that
    finds no path is withdrawn from the solutions of the stages of its action (so the feedback
    sees that action fail, as it did when transits were planned at once) and the search jumps
    back to that action for its next outcome: the transit depends on that action's outcome and
    the ones before only, so no later choice can fix it. Counted budgets bound the planning here
    as anywhere (each planner attempt is spent).
    """

    type_name = "Task"

    def __init__(self, name: str, children: Sequence[Stage], type_name: str | None = None) -> None:
        super().__init__(name, children, type_name)
        #: where the last search first reached each action (index >= 1), to resume a revised plan
        self.checkpoints: dict[int, Checkpoint] = {}
        self._floor: int | None = None  # the first action of a resumed search: below it is the prefix it skipped

    def reset(self) -> None:
        super().reset()
        self.checkpoints.clear()

    def _expand(self, state: InterfaceState, ctx: SearchContext) -> Iterator[Outcome]:
        deferred = ctx.defer_connects
        ctx.defer_connects = True
        try:
            yield from super()._expand(state, ctx)
        finally:
            ctx.defer_connects = deferred

    def resume(self, checkpoint: "Checkpoint", ctx: SearchContext) -> Generator[Outcome, None, None]:
        """The search from a checkpoint another task of the same plan prefix recorded: the same
        search the whole plan would make from the moment it first reached `checkpoint.index`
        (the counted work spent by then restored), for as long as it does not need the prefix.
        `PrefixNeeded` when it would go back into it: its outcome exhausted, or a backjump
        (a transit of the prefix without a path among them) to an action before it."""
        self.calls += 1
        ctx.spend()
        ctx.attempts = checkpoint.attempts
        ctx.queries_at_start = (ctx.meter() if ctx.meter is not None else 0) - checkpoint.queries
        deferred, ctx.defer_connects, self._floor = ctx.defer_connects, True, checkpoint.index
        try:
            for outcome in self._chain(checkpoint.index, checkpoint.outcome, ctx):
                self.solutions.append(outcome)
                yield outcome
        except Backjump as jump:  # the resumed action's culprit is in the prefix
            raise PrefixNeeded(f"action {jump.target + 1} of the prefix must choose again") from jump
        finally:
            ctx.defer_connects, self._floor = deferred, None
        raise PrefixNeeded(f"every way on from action {checkpoint.index} needs another outcome of the prefix")

    def _chain(self, index: int, sofar: Outcome, ctx: SearchContext) -> Iterator[Outcome]:
        if index == len(self._children):
            yield self._connected(sofar, ctx)
            return
        if index and index not in self.checkpoints:
            self.checkpoints[index] = Checkpoint(index, unplanned(sofar), ctx.attempts, ctx.queries())
        stream = self._children[index].expand(sofar.state, ctx)
        for step in stream:
            owned = replace(step, pending=tuple(replace(p, owner=index) for p in step.pending))
            try:
                yield from self._chain(index + 1, join(sofar, owned), ctx)
            except Backjump as jump:
                if jump.target < index:  # the culprit is further back: unwind this action too
                    stream.close()
                    if index == self._floor:
                        raise PrefixNeeded(f"action {jump.target + 1} of the prefix must choose again") from jump
                    raise
                # the culprit is this action: go on with its next outcome

    def _connected(self, outcome: Outcome, ctx: SearchContext) -> Outcome:
        """`outcome` with every pending transit planned in its place (Backjump on the first that fails)."""
        planned: list[Outcome] = []
        for pending in outcome.pending:
            owner = pending.owner if pending.owner is not None else len(self._children) - 1
            action = self._children[owner]
            began = time.perf_counter()
            path = pending.connect.resolve(ctx)
            if isinstance(action, ActionContainer):
                action.time_s += time.perf_counter() - began
            if path is None:
                self._withdraw(action, pending.connect)
                raise Backjump(owner, f"a transit of {action.name} found no path")
            planned.append(path)
        segments = list(outcome.segments)
        for pending, path in reversed(list(zip(outcome.pending, planned))):  # later places first: earlier ones hold
            segments[pending.position:pending.position] = [replace(s, step=pending.step) for s in path.segments]
        return Outcome(outcome.state, tuple(segments), outcome.cost + sum(p.cost for p in planned))

    @staticmethod
    def _withdraw(action: Stage, connect: Connect) -> None:
        """Drop the outcomes that rely on a transit that found no path from the solutions of the
        action's stages: they were never solutions."""
        for stage in action.walk():
            stage.solutions[:] = [o for o in stage.solutions if not any(p.connect is connect for p in o.pending)]


@dataclass(frozen=True)
class Checkpoint:
    """Where a task's search first reached action `index` (from 0): the prefix's outcome, its
    transits not planned (fresh connects: planning them again draws the same random numbers at
    the same moment as a search of the whole plan would), and the counted work spent by then."""

    index: int
    outcome: Outcome
    attempts: int
    queries: int


def unplanned(outcome: Outcome) -> Outcome:
    """`outcome` with each pending transit a fresh connect (the same stage and start, not planned)."""
    return replace(outcome, pending=tuple(replace(p, connect=Connect(p.connect.stage, p.connect.start))
                                          for p in outcome.pending))


class PrefixNeeded(Exception):
    """A resumed search (`Task.resume`) would have to choose again in the prefix it skipped."""
