"""OMPL's RRT-Connect through motion/planners.py `plan_rrt_connect` (real OMPL, plain validity callables).

test_motion_planners.py covers interpolation, `first_invalid` and shortcutting; this file covers
the planner itself: the paths it returns are valid along their whole interpolation, it is
reproducible under a seed, and it answers None, within its budget of validity checks, when there
is no path.
"""

from __future__ import annotations

import numpy as np

from vilain_tamp.motion.planners import first_invalid, interpolate, plan_rrt_connect

Q0 = np.zeros(6)
Q1 = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
LOWER, UPPER = -np.ones(6), 2 * np.ones(6)


def wall(q) -> bool:
    """A wall across joint 0 between the ends, open only where joint 1 is above 0.5."""
    return not (0.4 < q[0] < 0.6 and q[1] < 0.5)


def enclosed(q) -> bool:
    """Q1 sits in a pocket: a closed shell of invalid configurations around it."""
    return not (0.2 < np.max(np.abs(np.asarray(q) - Q1)) < 0.3)


def counting(is_valid):
    """`is_valid` that counts its calls (in `.calls`)."""
    def check(q) -> bool:
        check.calls += 1
        return is_valid(q)
    check.calls = 0
    return check


def test_rrt_connect_goes_round_the_wall_and_stays_valid_along_the_path():
    path = plan_rrt_connect(Q0, Q1, wall, LOWER, UPPER, 20_000, np.random.default_rng(7), resolution=0.005)
    assert path is not None and len(path) >= 3  # the straight line is blocked
    assert first_invalid([Q0, Q1], wall, 0.005) is not None
    assert np.array_equal(path[0], Q0) and np.array_equal(path[-1], Q1)
    assert first_invalid(path, wall, 0.0005) is None  # ten times finer than it was planned at
    for a, b in zip(path, path[1:]):
        for q in interpolate(a, b, 0.0005):
            assert wall(q) and np.all(q >= LOWER - 1e-12) and np.all(q <= UPPER + 1e-12)
    assert max(q[1] for q in path) > 0.5  # it went through the opening


def test_rrt_connect_is_reproducible_under_a_seed():
    runs = [plan_rrt_connect(Q0, Q1, wall, LOWER, UPPER, 20_000, np.random.default_rng(3), resolution=0.005) for _ in range(3)]
    assert all(run is not None for run in runs)
    first = np.array(runs[0])
    for other in runs[1:]:
        assert np.array(other).shape == first.shape and np.array_equal(np.array(other), first)


def test_rrt_connect_returns_none_for_an_enclosed_goal_after_its_counted_checks():
    assert enclosed(Q0) and enclosed(Q1)  # both ends are valid: only the shell separates them
    runs = []
    for _ in range(2):
        check = counting(enclosed)
        assert plan_rrt_connect(Q0, Q1, check, LOWER, UPPER, 3_000, np.random.default_rng(0)) is None
        runs.append(check.calls)
    # it stops between iterations once 3 000 checks are spent: the one under way finishes
    assert 3_000 <= runs[0] < 3_500
    assert runs[0] == runs[1]  # the count and the seed decide where it stops, not the clock


def test_rrt_connect_stops_when_its_outer_limit_says_so():
    check = counting(enclosed)
    assert plan_rrt_connect(Q0, Q1, check, LOWER, UPPER, 10**9, np.random.default_rng(0),
                            stop=lambda: check.calls > 500) is None
    assert 500 < check.calls < 1_000


def test_rrt_connect_returns_none_at_once_for_an_invalid_start():
    check = counting(lambda q: q[0] > 0.01)
    assert plan_rrt_connect(Q0, Q1, check, LOWER, UPPER, 20_000, np.random.default_rng(0)) is None
    assert check.calls < 10  # no search at all


def test_rrt_connect_checks_its_answer_at_the_resolution_it_is_given():
    """A sliver of an obstacle thinner than OMPL's own step: a coarse resolution lets the straight
    line through it, the fine one never returns a path that crosses it."""
    sliver = lambda q: not (0.5 < q[0] < 0.5004 and abs(q[1]) < 0.9)  # noqa: E731
    coarse = plan_rrt_connect(Q0, Q1, sliver, LOWER, UPPER, 10_000, np.random.default_rng(1), resolution=0.03)
    assert coarse is not None and first_invalid(coarse, sliver, 0.0002) is not None
    fine = plan_rrt_connect(Q0, Q1, sliver, LOWER, UPPER, 10_000, np.random.default_rng(1), resolution=0.0002)
    assert fine is None or first_invalid(fine, sliver, 0.0002) is None
