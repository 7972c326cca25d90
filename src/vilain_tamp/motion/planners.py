"""Path planners as small functions over plain callables (after caelan's motion-planners).

`is_valid(q) -> bool` is all a planner knows about the world; `resolution(qa, qb) -> n` says
into how many equal sub-steps a straight joint step must be cut so that nothing moves too far
between two checks (the motion level derives it from the arm's geometry, world/sweep.py).
Paths are lists of numpy joint vectors. Joint interpolation is tried first; OMPL's RRT-Connect
is the fallback, its path then shortened deterministically and re-checked densely.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any, Callable, Sequence

import numpy as np

Config = np.ndarray
Validity = Callable[[Config], bool]
Resolution = Callable[[Config, Config], int]
#: `clearance(q)`: negative when q is invalid, else how far (m) every moving point may travel from q
#: with every configuration on the way still valid; a number, or a vector of such distances, one
#: per part of the moving body (each with its own `travel` entry)
Clearance = Callable[[Config], "float | np.ndarray"]
#: `travel(qa, qb)`: an upper bound (m) on how far any moving point goes on the straight step qa -> qb
#: (a vector: per part, matching `clearance`)
Travel = Callable[[Config, Config], "float | np.ndarray"]

#: Largest joint step (rad) between two checks when no geometric resolution is given, and the
#: step OMPL uses while searching (its answer is then re-checked at the given resolution).
CHECK_RESOLUTION = 0.03


def joint_resolution(max_step: float = CHECK_RESOLUTION) -> Resolution:
    """Sub-steps such that no joint moves more than `max_step` radians between two checks."""
    def steps(q0: Config, q1: Config) -> int:
        return max(1, int(np.ceil(np.max(np.abs(np.asarray(q1) - np.asarray(q0))) / max_step)))
    return steps


def _resolution(resolution: Resolution | float) -> Resolution:
    return resolution if callable(resolution) else joint_resolution(float(resolution))


def interpolate(q0: Config, q1: Config, resolution: Resolution | float = CHECK_RESOLUTION) -> list[Config]:
    """Waypoints from q0 to q1 (both included), as many as `resolution` asks for."""
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    steps = max(1, int(_resolution(resolution)(q0, q1)))
    # one vectorised expression; per element the same operations as q0 + (q1 - q0) * (i / steps)
    fractions = np.arange(steps + 1, dtype=float) / steps
    return list(q0 + fractions[:, None] * (q1 - q0))


def first_invalid(path: Sequence[Config], is_valid: Validity, resolution: Resolution | float = CHECK_RESOLUTION) -> Config | None:
    """The first configuration along the densely interpolated path that is invalid, if any."""
    if path and not is_valid(path[0]):
        return path[0]
    steps = _resolution(resolution)
    for a, b in zip(path, path[1:]):
        for q in interpolate(a, b, steps)[1:]:
            if not is_valid(q):
                return q
    return None


def first_blocked(path: Sequence[Config], clearance: Clearance, resolution: Resolution | float, travel: Travel) -> Config | None:
    """`first_invalid` by clearance: the same configurations are candidates and the same first
    invalid one is returned, but a configuration within the clearance of a checked one (counted
    along the path, so it holds across waypoints) is known free and skipped.

    `clearance` and `travel` may answer one number or a vector (one entry per part of the arm,
    each part with its own bound); a configuration is within the clearance when every entry of
    the travel to it is. Why it is the same verdict: every moving point's path from a checked q
    to a skipped q' is at most the summed travel bounds of the steps between them.
    """
    found = first_blocked_step(path, clearance, resolution, travel)
    return None if found is None else found[1]


#: how many configurations past a checked one `first_blocked_step` considers skipping at once
LOOKAHEAD = 64


def first_blocked_step(path: Sequence[Config], clearance: Clearance, resolution: Resolution | float,
                       travel: Travel) -> tuple[int, Config] | None:
    """`first_blocked` with where: (k, q) where q is the first invalid configuration and k the
    step path[k-1] -> path[k] it lies on (0 when path[0] itself is invalid), or None."""
    if not path:
        return None
    steps = _resolution(resolution)
    points = [np.asarray(path[0], float)]
    owner = [0]  # the step each point lies on
    rises = [np.zeros_like(np.atleast_1d(np.asarray(travel(path[0], path[0]), float)))]
    counts = [1]
    for k, (a, b) in enumerate(zip(path, path[1:]), start=1):
        sub = interpolate(a, b, steps)[1:]
        points += sub
        owner += [k] * len(sub)
        rises.append(np.atleast_1d(np.asarray(travel(a, b), float)) / len(sub))
        counts.append(len(sub))
    n = len(points)
    # reach[i]: travel bound from path[0] to points[i] along the path, per entry
    reach = np.repeat(np.array(rises), counts, axis=0).cumsum(axis=0)
    k = 0
    while k < n:
        free_for = clearance(points[k])
        if not (np.asarray(free_for) >= 0).all():  # negative: invalid (and a NaN is never taken as free)
            return owner[k], points[k]
        ahead = reach[k + 1:k + 1 + LOOKAHEAD]
        within = (ahead - reach[k] <= free_for).all(axis=1)
        k += 1 + (int(within.argmin()) if not within.all() else len(within))
    return None


#: configurations `SegmentCheck` probes, coarse to fine, before walking a segment by clearance
PROBES = 5


class SegmentCheck:
    """Is the straight joint step a -> b free at `resolution`? Memoised by its end points.

    Why: shortcutting draws the same segments again and re-checks the whole path at the end;
    a segment's verdict depends on its two end points alone (the validity of a configuration
    is a pure function), so each is checked once. Only the verdict is needed, not the first
    invalid configuration, so the sub-steps are visited coarse to fine: a blocked segment is
    usually found out after a few checks. The configurations checked are exactly those of
    `first_invalid([a, b], ...)`, so the verdict is the same.
    """

    def __init__(self, is_valid: Validity, resolution: Resolution | float = CHECK_RESOLUTION,
                 clearance: Clearance | None = None, travel: Travel | None = None) -> None:
        self.is_valid = is_valid
        self.steps = _resolution(resolution)
        self.by_clearance = (clearance, travel) if clearance is not None and travel is not None else None
        self._known: dict[bytes, bool] = {}

    def free(self, a: Config, b: Config) -> bool:
        """True if `a` and every sub-step towards `b` (included) is valid. With a clearance the
        sub-steps are walked by `first_blocked` instead (the same verdict, fewer checks)."""
        key = a.tobytes() + b.tobytes()
        known = self._known.get(key)
        if known is None:
            points = interpolate(a, b, self.steps)
            order = _coarse_to_fine(len(points))
            if self.by_clearance is not None:
                # a few coarse probes first: most blocked shortcuts are found out by one of them
                clearance, travel = self.by_clearance
                known = all(self.is_valid(points[k]) for k in order[:PROBES]) and \
                    first_blocked([a, b], clearance, self.steps, travel) is None
            else:
                known = all(self.is_valid(points[k]) for k in order)
            self._known[key] = known
        return known

    def path_free(self, path: Sequence[Config]) -> bool:
        """The verdict of `first_invalid(path, ...) is None`."""
        if not path:
            return True
        if len(path) == 1:
            return bool(self.is_valid(path[0]))
        return all(self.free(a, b) for a, b in zip(path, path[1:]))


def _coarse_to_fine(n: int) -> list[int]:
    """0..n-1 in the order start, end, then halving strides (each index once)."""
    order = [0, n - 1] if n > 1 else [0]
    seen = set(order)
    stride = 1
    while stride < n:
        stride *= 2
    while stride > 1:
        for k in range(stride // 2, n, stride):
            if k not in seen:
                seen.add(k)
                order.append(k)
        stride //= 2
    return order


def shortcut(path: list[Config], is_valid: Validity, rng: np.random.Generator, rounds: int = 60,
             resolution: Resolution | float = CHECK_RESOLUTION, check: SegmentCheck | None = None) -> list[Config]:
    """Deterministic random shortcutting: replace a sub-path by a straight segment when valid."""
    path = [np.asarray(q, float) for q in path]
    check = check if check is not None else SegmentCheck(is_valid, resolution)
    for _ in range(rounds):
        if len(path) <= 2:
            break
        i, j = sorted(rng.choice(len(path), size=2, replace=False))
        if j - i < 2:
            continue
        if check.free(path[i], path[j]):
            path = path[: i + 1] + path[j:]
    return path


def plan_rrt_connect(
    q0: Config,
    q1: Config,
    is_valid: Validity,
    lower: Sequence[float],
    upper: Sequence[float],
    max_checks: int,
    rng: np.random.Generator,
    resolution: Resolution | float = CHECK_RESOLUTION,
    clearance: Clearance | None = None,
    travel: Travel | None = None,
    stop: Callable[[], bool] | None = None,
) -> list[Config] | None:
    """OMPL RRT-Connect in joint space, then shortcutting; None when no path was found.

    The search is bounded by counted work, not time: it ends once OMPL's validity checker has
    answered `max_checks` configurations. OMPL asks its termination condition (here one made
    from a callable, evaluated in the planner's own thread, no timer) before every RRT-Connect
    iteration, so the iteration under way finishes: where the search stops depends on the count
    and the seed alone. `stop()`, when given, is asked there too: an outer safety limit (the
    caller knows whether it fired).

    OMPL searches at its own coarse resolution; shortcuts and the final check use `resolution`,
    so a path it returns has been checked as densely as every other motion (walked by
    clearance when `clearance` and `travel` are given: the same verdicts).
    """
    ompl = _ompl()
    if ompl is None:
        return None
    ob, og, ou = ompl
    # OMPL seeds every planner from one process-wide generator; reseeding it before each query
    # (it warns, silenced below, and reseeds) makes each query depend on our seed alone.
    ou.RNG.setSeed(int(rng.integers(1, 2**31 - 1)))
    dim = len(q0)
    space = ob.RealVectorStateSpace(dim)
    bounds = ob.RealVectorBounds(dim)
    for i in range(dim):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    space.setLongestValidSegmentFraction(CHECK_RESOLUTION / max(1e-9, space.getMaximumExtent()))
    setup = og.SimpleSetup(space)
    checks = 0

    def counted(s: Any) -> bool:  # an OMPL state (OMPL's bindings have no types)
        nonlocal checks
        checks += 1
        return bool(is_valid(np.array([s[i] for i in range(dim)])))

    def done() -> bool:
        return checks >= max_checks or (stop is not None and stop())

    setup.setStateValidityChecker(counted)
    start, goal = space.allocState(), space.allocState()
    for i in range(dim):
        start[i] = float(q0[i])
        goal[i] = float(q1[i])
    setup.setStartAndGoalStates(start, goal)
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
    solved = setup.solve(ob.PlannerTerminationCondition(done))
    if not solved or "Exact" not in str(solved):
        return None
    found = setup.getSolutionPath()
    path = [np.array([found.getState(k)[i] for i in range(dim)]) for k in range(found.getStateCount())]
    check = SegmentCheck(is_valid, resolution, clearance, travel)
    path = shortcut(path, is_valid, rng, resolution=resolution, check=check)
    if not check.path_free(path):  # OMPL checks at its own resolution; be strict
        return None
    return path


_OMPL_MODULES: tuple[ModuleType, ModuleType, ModuleType] | None = None


def _ompl() -> tuple[ModuleType, ModuleType, ModuleType] | None:
    """Import OMPL once, with its console output off (failures are reported as data instead)."""
    global _OMPL_MODULES
    if _OMPL_MODULES is None:
        try:
            from ompl import base as ob, geometric as og, util as ou
        except ImportError:  # pragma: no cover - ompl is a hard dependency
            return None
        ou.setLogLevel(ou.LOG_NONE)
        _OMPL_MODULES = (ob, og, ou)
    return _OMPL_MODULES
