"""Scaling: slice-and-serve with 1..8 foods, generated in code, timed end to end (TAMP solve).

Why: the benchmark's problems have at most two foods, so they cannot show how planning time grows
with plan length. Each scene is built in the scene format (the benchmark catalogue's parts): up to
four small foods on the tray, the rest on extra plates on the left of the table; the goal slices
every food and serves each into a dish of its own (SERVE_TO); a second table poses the family
as first written, dishes shared round robin, and reports which sizes fail. Problems of more than 8 goal
literals (5 foods and up) are planned with the greedy search of `search="auto"`
(symbolic/planner.py); A* with LM-cut ran out of 20 s from 6 foods. The ground truth (with
the true CanNotReach facts) comes from `tamp.reachability`. Target (issue 16): 8 foods <= 3 s, and
time growing no faster than linearly with plan length.

Run: MUJOCO_GL=egl .venv/bin/python benchmarks/scaling.py [--foods 8] [--repeat 3] [--figure out/scaling.png]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

from bench_mode import add_mode  # benchmarks/bench_mode.py

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.benchmark.catalogue import food_item, scene_dict
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.symbolic import plan_cache
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.tamp.reachability import ground_truth_problem
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, TampResult, solve
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import Scene

TARGET_EIGHT_FOODS_S = 3.0
# (food, where it starts, xy on the table); the first four share the tray, the rest get a plate each.
LAYOUT: list[tuple[str, str, tuple[float, float]]] = [
    ("carrot", "tray", (0.07, -0.085)),
    ("banana", "tray", (0.21, 0.085)),
    ("tomato", "tray", (0.21, -0.085)),
    ("orange", "tray", (0.07, 0.085)),
    ("apple", "plate3", (-0.45, -0.11)),
    ("potato", "plate4", (-0.45, 0.11)),
    ("lemon", "plate5", (-0.22, -0.3)),
    ("eggplant", "plate6", (-0.45, -0.33)),
]
# Each food is served into a dish of its own: a dish takes one serving (a second one finds "no room
# left"), and the bowl only slices up to about 0.118 m across (the orange's, 0.122 m, do not fit);
# the tray's foods go to the bowl and three plates, the others back onto the plate they came from.
SERVE_TO = {"carrot": "bowl", "banana": "plate", "tomato": "plate2", "orange": "plate7",
            "apple": "plate3", "potato": "plate4", "lemon": "plate5", "eggplant": "plate6"}
BASE_LOCATIONS = {"plate": (0.42, -0.22), "plate2": (0.42, 0.22), "bowl": (0.44, 0.0), "plate7": (0.16, -0.34)}


def scene_with(foods: int) -> Scene:
    """A slice-and-serve scene with the first `foods` foods of LAYOUT."""
    chosen = LAYOUT[:foods]
    locations = dict(BASE_LOCATIONS)
    locations.update({on: xy for _, on, xy in chosen if on != "tray"})
    name = f"slice_and_serve_{foods}_foods"
    data = scene_dict(name, f"generated: {foods} foods to slice and serve", locations, [])
    data["items"] = [food_item(food, on, xy, 1.570796) for food, on, xy in chosen] + data["items"]
    return parse(data, name)


#: the family as first posed: served round robin into three dishes, so from 4 foods on a dish is
#: shared (the orange into the bowl it does not fit, a second serving onto a plate). Kept as a
#: reported table of its own: what it shows is a limit of the system, not a time.
SHARED_DISHES = ("bowl", "plate", "plate2")


def goal_for(foods: int, shared: bool = False) -> list[Literal]:
    """Slice every food and serve it into its dish (SERVE_TO), or round robin over SHARED_DISHES."""
    goal: list[Literal] = []
    for index, (food, _, _) in enumerate(LAYOUT[:foods]):
        dish = SHARED_DISHES[index % len(SHARED_DISHES)] if shared else SERVE_TO[food]
        goal.append(Literal(Atom("isSliced", (food,))))
        goal.append(Literal(Atom("Served", (food, dish))))
    return goal


def problem_for(scene: Scene, foods: int, shared: bool = False) -> Problem:
    return ground_truth_problem(scene, goal_for(foods, shared), name=f"slice_and_serve_{foods}_foods")


def measure(foods: int, repeat: int, shared: bool = False) -> dict[str, float | int | bool | str]:
    """Median times of `repeat` solves, after one that compiles the model (not timed)."""
    domain = load_domain()
    scene = scene_with(foods)
    problem = problem_for(scene, foods, shared)
    cache = KitchenCache()
    solve(domain, problem, scene, TampBudget(seed=0), cache=cache)
    runs: list[TampResult] = []
    for _ in range(repeat):
        plan_cache.clear()  # every timed solve pays for its Fast Downward call
        runs.append(solve(domain, problem, scene, TampBudget(seed=0), cache=cache))
    last = runs[-1]
    why = "" if last.success else (" ".join(last.feedback.message.split())[:160] if last.feedback else "failed")
    return {
        "foods": foods,
        "plan_length": int(last.stats.plan_length or 0),
        "total_s": statistics.median(r.stats.total_s or 0.0 for r in runs),
        "task_s": statistics.median(r.stats.task_planning_s for r in runs),
        "motion_s": statistics.median(r.stats.motion_planning_s for r in runs),
        "success": all(r.success for r in runs),
        "why": why,
    }


def figure(rows: list[dict], path: Path) -> None:
    """Time against plan length, with the least-squares line through the origin for reference."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lengths = [row["plan_length"] for row in rows]
    totals = [row["total_s"] for row in rows]
    slope = sum(x * y for x, y in zip(lengths, totals)) / max(1e-9, sum(x * x for x in lengths))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(lengths, totals, "o-", label="TAMP solve (total)")
    ax.plot(lengths, [row["motion_s"] for row in rows], "s--", label="motion planning")
    ax.plot(lengths, [row["task_s"] for row in rows], "^:", label="Fast Downward")
    ax.plot([0, max(lengths)], [0, slope * max(lengths)], color="grey", lw=0.8, label=f"linear ({slope * 1e3:.0f} ms/step)")
    for row in rows:
        ax.annotate(str(row["foods"]), (row["plan_length"], row["total_s"]), textcoords="offset points", xytext=(4, 4))
    ax.axhline(TARGET_EIGHT_FOODS_S, color="red", lw=0.8, ls="--", label="8-food target")
    ax.set_xlabel("plan length (actions)")
    ax.set_ylabel("median time (s)")
    ax.set_title("slice and serve, 1..8 foods (labels: foods)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--foods", type=int, default=8, help="largest number of foods (1..8)")
    parser.add_argument("--repeat", type=int, default=3, help="timed solves per size (median taken)")
    parser.add_argument("--figure", type=Path, default=Path("out/scaling.png"))
    add_mode(parser, "every size up to --foods with --repeat solves each, and the family as first posed")
    args = parser.parse_args(argv)
    print(f"environment: {current_environment().describe()}")
    began = time.perf_counter()
    sizes = list(range(1, min(8, args.foods) + 1)) if args.full else [n for n in (1, 2, 4) if n <= args.foods]
    repeat = max(1, args.repeat) if args.full else 1
    print(f"{'foods':>5s} {'steps':>6s} {'total s':>8s} {'FD s':>7s} {'motion s':>9s} {'ms/step':>8s}  ok")
    rows = []
    for foods in sizes:
        row = measure(foods, repeat)
        rows.append(row)
        per_step = 1e3 * row["total_s"] / max(1, row["plan_length"])
        print(f"{foods:5d} {row['plan_length']:6d} {row['total_s']:8.3f} {row['task_s']:7.3f} {row['motion_s']:9.3f} "
              f"{per_step:8.1f}  {row['success']} {row['why']}", flush=True)
    figure(rows, args.figure)
    largest = rows[-1]
    first_rate = rows[0]["total_s"] / max(1, rows[0]["plan_length"])
    last_rate = largest["total_s"] / max(1, largest["plan_length"])
    print(f"\n{'measure':44s} {'median':>10s} {'target':>10s}")
    label = f"{largest['foods']}-food slice and serve (TAMP solve)"
    print(f"{label:44s} ", end="")
    print(f"{largest['total_s']:9.3f}s {TARGET_EIGHT_FOODS_S:9.3f}s")
    print(f"{'time per plan step, smallest -> largest':44s} {1e3 * first_rate:7.1f}->{1e3 * last_rate:.1f} ms "
          f"(linear or better if it does not grow)")
    if args.full:
        print("\nthe family as first posed, dishes shared round robin (one solve each; failing rows are the result):")
        for foods in sizes:
            row = measure(foods, 1, shared=True)
            print(f"{foods:5d} {row['plan_length']:6d} {row['total_s']:8.3f}  {row['success']} {row['why']}", flush=True)
    print(f"figure: {args.figure}; wall time {time.perf_counter() - began:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
