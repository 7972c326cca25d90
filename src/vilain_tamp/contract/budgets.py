"""The budgets of a planning search and why one stopped: shared by the motion level, TAMP and the
interfaces that set them (issue 25, "budgets that do not depend on the machine").

The motion search is bounded by counted work (stage attempts, collision queries, RRT-Connect
validity checks), so the same inputs, seed and environment give the same plan on a quiet or a
loaded machine. Wall-clock time is only an outer safety limit, generous beside what the counted
budgets take; when it is hit the result says so (`WALL_CLOCK_LIMIT`), never mixed up with a
counted budget running out. The calibration below was measured on the quiet 2-core development
machine (benchmarks' 58 reference problems, tests/data/reference_plans.json).
"""

from __future__ import annotations

__all__ = ["COLLISION_QUERIES", "HOPELESS", "MAX_QUERIES", "MAX_STAGE_ATTEMPTS", "RRT_MAX_CHECKS", "STAGE_ATTEMPTS",
           "STOP_REASONS", "WALL_CLOCK_LIMIT", "WALL_CLOCK_LIMIT_S"]

#: Why a motion search stopped before it had an answer. The first two are counted budgets running
#: out (the same on any machine); the wall-clock limit is the safety net, which a search within its
#: counted budgets should never meet; hopeless is no budget but a failure no earlier choice can
#: change (motion/containers.py).
STAGE_ATTEMPTS = "stage_attempts"
COLLISION_QUERIES = "collision_queries"
WALL_CLOCK_LIMIT = "wall_clock_limit"
HOPELESS = "hopeless"
STOP_REASONS = (STAGE_ATTEMPTS, COLLISION_QUERIES, WALL_CLOCK_LIMIT, HOPELESS)

#: Stage attempts one motion search may make.
MAX_STAGE_ATTEMPTS = 200_000
#: Collision queries one motion search may make (one per `mj_collision` run for a query, counted
#: by the world's collision checker): the counted budget that ends a long search. A query costs
#: about 35 µs inside RRT-Connect and up to 250 µs in the clearance walks of straight moves (with
#: their stage overhead), so this is 15 to 100 s of work; the reference problems need at most
#: 57 000 (pick_and_place/13, which fails after two RRT-Connect searches).
MAX_QUERIES = 400_000
#: Validity checks one RRT-Connect search may make (its budget, in place of the 1 s time limit it
#: had): 0.7 to 2.5 s of search. The reference problems' successful searches need at most 6 800
#: (slice_food/12 and slice_and_serve/12, with the knife in hand, about 0.8 s: under load their
#: 1 s limit ran out and other motions came back); their failing ones were still failing after
#: 25 000.
RRT_MAX_CHECKS = 20_000
#: The wall-clock safety limit (s) of one motion search: only a net for a search that cannot end
#: (a bug, a machine many times slower); three times the slowest run of the counted budgets.
WALL_CLOCK_LIMIT_S = 300.0
