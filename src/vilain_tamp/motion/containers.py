"""Containers: serial chains, alternatives and fallbacks of stages.

Search is depth-first over lazy outcome streams: a `Serial` container asks child i+1 to
extend each outcome of child i in turn, so when a later child finds nothing for one
outcome the earlier child is simply asked for its next one. Nested serials (a whole plan of
action containers) therefore backtrack across action boundaries for free.
"""

from __future__ import annotations

from typing import Iterator, Sequence

from vilain_tamp.motion.core import InterfaceState, Outcome, SearchContext, Stage


class Container(Stage):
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
            joined = Outcome(step.state, sofar.segments + step.segments, sofar.cost + step.cost)
            yield from self._chain(index + 1, joined, ctx)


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
        for count, outcome in enumerate(self._children[0].expand(state, ctx)):
            if count >= self.n:
                return
            yield outcome
