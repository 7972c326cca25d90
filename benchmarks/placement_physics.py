"""Time of the placement judgement: one release simulated in the compact model of world/settle.py.

Run: python benchmarks/placement_physics.py [--repeats N]. Judges a set of releases on
slice_and_serve/07's kitchen (a cucumber across the plate and off its edge, one food's slices
in the bowl, a second food's slices on the first's, a carrot on the bowl's rim, a cucumber on
the tray and on the cutting board, at a grid of positions and turns) with `judge_release`, each
a fresh simulation (the verdict cache is emptied before each; the compiled models are kept, as
within one process), and prints the median and the 90th percentile per placement beside the
target of 30 ms, then the first compile of a model. Seconds with the defaults.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.motion.placement import judge_release
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import from_xyz_yaw
from vilain_tamp.world.settle import forget_verdicts
from vilain_tamp.world.state import initial_state

TARGET_MS = 30.0  # issue 27: at most 30 ms per placement checked (median)


def releases(world: MotionWorld):
    """(label, state, object, location, release pose) for the placements judged."""
    scene = world.scene
    start = initial_state(world.model)
    bowl, plate, tray, board = (scene.location(n) for n in ("bowl", "plate", "tray", "cutting_board"))
    piled = start.add_object(slices_name("cucumber"), from_xyz_yaw((bowl.centre[0], bowl.centre[1] + 0.015,
                                                                    bowl.surface_z + 0.006), 0.0), on="bowl")
    for dx in (0.0, 0.03, 0.06, 0.1):
        for yaw in (0.0, math.pi / 6, math.pi / 2):
            xy = (plate.centre[0] + dx, plate.centre[1])
            yield "cucumber on the plate", start, "cucumber", "plate", from_xyz_yaw((*xy, plate.surface_z + 0.0245), yaw)
            yield "cucumber on the tray", start, "cucumber", "tray", from_xyz_yaw(
                (tray.centre[0] + dx, tray.centre[1], tray.surface_z + 0.0245), yaw)
            yield "cucumber on the board", start, "cucumber", "cutting_board", from_xyz_yaw(
                (board.centre[0] + dx / 2, board.centre[1], board.surface_z + 0.0245), yaw)
    for dy in (-0.03, -0.015, 0.0, 0.015, 0.03):
        for yaw in (0.0, math.pi / 3):
            xy = (bowl.centre[0], bowl.centre[1] + dy)
            yield "slices in the bowl", start, slices_name("carrot"), "bowl", from_xyz_yaw((*xy, bowl.surface_z + 0.006), yaw)
            yield "slices on slices", piled, slices_name("carrot"), "bowl", from_xyz_yaw((*xy, bowl.surface_z + 0.016), yaw)
    for yaw in (0.0, math.pi / 4):
        yield "carrot on the rim", start, "carrot", "bowl", from_xyz_yaw((*bowl.centre, bowl.top_z + 0.02), yaw)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs of the whole set (default 3)")
    args = parser.parse_args()
    print(f"environment: {current_environment().describe()}")
    world = MotionWorld(build_model(load_problem("slice_and_serve", 7).scene()))
    cases = list(releases(world))
    compile_s = []
    for _label, state, obj, location, pose in cases:  # the first of each shape set compiles its model
        began = time.perf_counter()
        judge_release(world, state, obj, location, pose)
        compile_s.append(time.perf_counter() - began)
    times: dict[str, list[float]] = {}
    for _ in range(max(1, args.repeats)):
        for label, state, obj, location, pose in cases:
            forget_verdicts()
            began = time.perf_counter()
            judge_release(world, state, obj, location, pose)
            times.setdefault(label, []).append(time.perf_counter() - began)
    every = [t for series in times.values() for t in series]
    print(f"placement judgement: {len(cases)} releases x {max(1, args.repeats)} runs, each a fresh simulation")
    header = f"{'placement':<24}{'n':>5}{'median ms':>11}{'p90 ms':>9}"
    print(header)
    print("-" * len(header))
    for label, series in times.items():
        ordered = sorted(series)
        print(f"{label:<24}{len(series):>5}{1000 * statistics.median(series):>11.1f}"
              f"{1000 * ordered[int(0.9 * (len(ordered) - 1))]:>9.1f}")
    ordered = sorted(every)
    print("-" * len(header))
    print(f"{'all':<24}{len(every):>5}{1000 * statistics.median(every):>11.1f}{1000 * ordered[int(0.9 * (len(ordered) - 1))]:>9.1f}"
          f"   target: median <= {TARGET_MS:.0f} ms")
    print(f"first judgement of each case (compiles a model per location and shapes once): "
          f"max {1000 * max(compile_s):.1f} ms")


if __name__ == "__main__":
    main()
