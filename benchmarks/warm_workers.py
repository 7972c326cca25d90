"""Warm Ray workers (issue 30, deliverable 4): Ray's wall time against the local runner's, the
overhead per episode, and the records of warm runs equal to those of fresh-process runs.

Sweeps the packaged benchmark (rules interpreter, N_CP,max 0) three ways, each in its own
process: the local runner, Ray with warm actors (the default) and Ray with a fresh worker per
episode, on a local cluster of --workers CPUs. For each it prints the wall time of the sweep
(cluster start and stop included), the ratio to the local runner's, and the overhead per
episode: what a worker spends beyond the episodes' own time (`time.total_s`),
(wall x workers - sum of episode times) / episodes, once over the whole sweep (start-up
included) and once from the first recorded episode on (the steady state: the start-up left out).
Then it asserts that every record of the Ray sweeps equals the local runner's but for measured
times (evaluation/same_records.py), and exits 1 if not.

Run: MUJOCO_GL=egl .venv/bin/python benchmarks/warm_workers.py [--full] [--workers 2]
     [--ways local,warm,fresh] [--work DIR]
The default is three problems of each task (15 episodes); --full sweeps the whole benchmark.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py

from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.evaluation.same_records import record_differences

WAYS = {"local": {"backend": "local"}, "warm": {"backend": "ray", "ray_workers": "warm"},
        "fresh": {"backend": "ray", "ray_workers": "fresh"}}
TARGET_RATIO = 1.3  # issue 30: Ray on one machine within 1.3x of the local runner's wall time
TARGET_OVERHEAD_S = 0.3  # issue 30: overhead <= 0.3 s per episode
_SWEEP = """
import json, sys, time
from vilain_tamp.api import evaluate
settings = json.loads(sys.argv[1])
started = time.time()
evaluation = evaluate(settings.pop("out"), interpreters=("rules",), max_cp=0, **settings)
print(json.dumps({"started": started, "wall_s": evaluation.outcome.wall_s}))
"""


def sweep(out: Path, way: str, workers: int, limit: int | None) -> dict:
    """One sweep in its own process; its wall time and episode figures."""
    shutil.rmtree(out, ignore_errors=True)
    settings = {"out": str(out), "workers": workers, "limit": limit, **WAYS[way]}
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    run = subprocess.run([sys.executable, "-c", _SWEEP, json.dumps(settings)], check=True, capture_output=True,
                         text=True, env=env)
    timing = json.loads(run.stdout.strip().splitlines()[-1])
    lines = [json.loads(text) for text in (out / "results.jsonl").read_text(encoding="utf-8").splitlines() if text]
    own = sorted(((out / line["episode"]).stat().st_mtime, float(line["time"]["total_s"])) for line in lines)
    episodes = len(lines)
    wall = float(timing["wall_s"])
    first_done = own[0][0] - float(timing["started"])  # when the first record was written
    steady = max(0.0, wall - first_done)
    return {"way": way, "episodes": episodes, "wall_s": wall,
            "overhead_s": (wall * workers - sum(t for _, t in own)) / episodes,
            "steady_overhead_s": (steady * workers - sum(t for _, t in own[1:])) / max(1, episodes - 1),
            "episode_s": sum(t for _, t in own) / episodes}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--ways", default="local,warm,fresh", help="comma-separated: local, warm, fresh")
    parser.add_argument("--work", type=Path, default=Path("out/bench-warm-workers"))
    add_mode(parser, "the whole packaged benchmark (default: its first 3 problems of each task)")
    args = parser.parse_args(argv)
    ways = [way for way in args.ways.split(",") if way]
    if any(way not in WAYS for way in ways) or "local" not in ways:
        parser.error(f"--ways: choose among {', '.join(WAYS)}, local among them")
    if importlib.util.find_spec("ray") is None:
        print("ray: not installed (pip install -e '.[ray]'); only the local runner is measured")
        ways = ["local"]
    print(f"environment: {current_environment().describe()}")
    args.work.mkdir(parents=True, exist_ok=True)
    rows = {way: sweep(args.work / way, way, args.workers, None if args.full else 3) for way in ways}
    local = rows["local"]
    print(f"\npackaged benchmark{'' if args.full else ' (3 problems a task)'}, {local['episodes']} episodes, "
          f"rules interpreter, N_CP,max 0, {args.workers} workers")
    print(f"{'way':6s} {'wall s':>8s} {'/ local':>8s} {'episode s':>10s} {'overhead s':>11s} {'steady s':>9s}")
    for row in rows.values():
        print(f"{row['way']:6s} {row['wall_s']:8.1f} {row['wall_s'] / local['wall_s']:8.2f} {row['episode_s']:10.3f} "
              f"{row['overhead_s']:11.3f} {row['steady_overhead_s']:9.3f}")
    differences = {way: record_differences(args.work / "local", args.work / way) for way in ways if way != "local"}
    for way, found in differences.items():
        print(f"records of {way} against local: {'the same' if not found else f'{len(found)} differ'}")
        for line in found[:10]:
            print(f"  {line}")
    measures = [Measure(f"overhead per episode, {row['way']} (a mean)", row["steady_overhead_s"],
                        TARGET_OVERHEAD_S if row["way"] != "fresh" else None, note="from the first record on")
                for row in rows.values()]
    measures += [Measure(f"wall time, {way} / local", rows[way]["wall_s"] / local["wall_s"],
                         TARGET_RATIO if way == "warm" else None, unit="x", note="cluster start included")
                 for way in ways if way != "local"]
    print_measures(measures)
    return 1 if any(differences.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
