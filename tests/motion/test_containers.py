"""The search semantics of the containers, on plain callables (no geometry)."""

from vilain_tamp.motion.containers import Alternatives, Fallbacks, Limit, Serial
from vilain_tamp.motion.core import FunctionStage, InterfaceState, Outcome
from vilain_tamp.motion.planning import plan_stages


def choices(name, values, cost=lambda v: 0.0):
    """A generator stage that offers each value as property `name`."""

    def fn(stage, state, ctx):
        for value in values:
            yield Outcome(state.with_properties(**{name: value}), cost=cost(value))

    return FunctionStage(f"choose {name}", fn, type_name="Generator")


def require(predicate, comment):
    def fn(stage, state, ctx):
        if predicate(state.properties):
            yield Outcome(state)
        else:
            stage.fail("collision", comment, robot="a_bot", collisions=(("x", "y"),))

    return FunctionStage("check", fn, type_name="Check")


def test_serial_backtracks_across_children():
    # The first grasp blocks the second action; the search must revise the first choice.
    first = Serial("pick_1", [choices("grasp", [0, 1, 2])])
    second = Serial("slice_2", [require(lambda p: p["grasp"] == 2, "blocked by the fixture grasp")])
    result = plan_stages(Serial("plan", [first, second]), InterfaceState(world=None))
    assert result.success
    assert result.solution.state.properties["grasp"] == 2
    check = second.children[0]
    assert len(check.failures) == 2 and check.failures[0].comment == "blocked by the fixture grasp"
    assert check.failures[0].stage_path == ("plan", "slice_2", "check")
    assert len(first.solutions) == 3


def test_failure_is_kept_when_everything_fails():
    root = Serial("plan", [choices("g", [1, 2]), require(lambda p: False, "never")])
    result = plan_stages(root, InterfaceState(world=None))
    assert not result.success and result.solution is None
    assert [f.kind for f in root.children[1].failures] == ["collision", "collision"]


def test_alternatives_yield_cheapest_first():
    alt = Alternatives("alt", [choices("v", [5, 3]), choices("v", [4])])
    alt_costs = [o.state.properties["v"] for o in alt.expand(InterfaceState(None), _ctx())]
    assert alt_costs == [5, 3, 4] or alt_costs == sorted(alt_costs)  # cost is 0: stable order
    costed = Alternatives("alt", [choices("v", [5, 3], cost=float), choices("v", [4], cost=float)])
    assert [o.state.properties["v"] for o in costed.expand(InterfaceState(None), _ctx())] == [3, 4, 5]


def test_fallbacks_ask_the_next_child_only_when_exhausted():
    calls = []

    def tracked(name, values):
        def fn(stage, state, ctx):
            calls.append(name)
            for value in values:
                yield Outcome(state.with_properties(v=value))

        return FunctionStage(name, fn)

    fb = Fallbacks("fb", [tracked("cheap", [1]), tracked("expensive", [2])])
    stream = fb.expand(InterfaceState(None), _ctx())
    assert next(stream).state.properties["v"] == 1
    assert calls == ["cheap"]
    assert next(stream).state.properties["v"] == 2
    assert calls == ["cheap", "expensive"]


def test_limit_bounds_backtracking_and_budget_stops_search():
    root = Serial("plan", [Limit("lim", choices("g", range(100)), 3), require(lambda p: False, "no")])
    result = plan_stages(root, InterfaceState(None))
    assert len(root.children[1].failures) == 3
    endless = Serial("plan", [choices("g", range(10**6)), require(lambda p: False, "no")])
    result = plan_stages(endless, InterfaceState(None), max_attempts=50)
    assert not result.success and "attempt limit" in result.budget_exhausted
    assert result.stop_reason == "stage_attempts" and result.attempts == 51


def _querying(queries: list[int], per_check: int):
    """`require` that also counts `per_check` collision queries in `queries[0]` per call."""
    check = require(lambda p: False, "no")
    inner = check._fn

    def fn(stage, state, ctx):
        queries[0] += per_check
        yield from inner(stage, state, ctx)

    check._fn = fn
    return check


def test_a_collision_query_budget_stops_the_search_after_counted_work():
    runs = []
    for _ in range(2):
        queries = [0]
        endless = Serial("plan", [choices("g", range(10**6)), _querying(queries, 7)])
        result = plan_stages(endless, InterfaceState(None), max_queries=100, meter=lambda queries=queries: queries[0])
        runs.append((result.stop_reason, result.attempts, result.queries, len(endless.children[1].failures)))
    # 15 checks of 7 queries pass the 100; the 16th check's attempt finds the budget gone (the
    # plan and the generator are one attempt each)
    assert runs[0] == ("collision_queries", 2 + 16, 105, 15) and runs[1] == runs[0]
    assert "collision query limit of 100" in result.budget_exhausted and result.queries == 105


def test_the_wall_clock_limit_is_a_stop_reason_of_its_own():
    endless = Serial("plan", [choices("g", range(10**6)), require(lambda p: False, "no")])
    result = plan_stages(endless, InterfaceState(None), wall_clock_limit_s=-1.0)  # already past
    assert not result.success and result.stop_reason == "wall_clock_limit"
    assert "wall-clock safety limit" in result.budget_exhausted and result.stop_reason == "wall_clock_limit"


def _ctx():
    from vilain_tamp.motion.core import SearchContext

    return SearchContext.create(10.0, 10_000, 0)
