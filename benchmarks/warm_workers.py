"""Warm Ray workers (issue 30, deliverable 4): Ray's wall time against the local runner's, the
overhead per episode, and the records of warm runs equal to those of fresh-process runs.

Sweeps the packaged benchmark (rules interpreter, N_CP,max 0) three ways, each in its own
process: the local runner, Ray with warm actors (the default) and Ray with a fresh worker per
episode, on a local cluster of --workers CPUs. For each it prints the wall time of the sweep
(cluster start and stop included), the ratio to the local runner's, and the mean overhead per
episode over the sweep, (wall x workers - sum of episode times) / episodes (start-up included).
Then, one worker each way, it runs PROBE episodes one after the other and takes the median of
each one's overhead, its wall time (submit to result) minus its own time (`time.total_s`): the
per-episode cost with the start-up left out (the first episode, which pays the start-up, is
printed apart). Last it asserts that every record of the Ray sweeps equals the local runner's
but for measured times (evaluation/same_records.py), and exits 1 if not.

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
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable

from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py

from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.evaluation.same_records import record_differences

WAYS = {"local": {"backend": "local"}, "warm": {"backend": "ray", "ray_workers": "warm"},
        "fresh": {"backend": "ray", "ray_workers": "fresh"}}
TARGET_RATIO = 1.3  # issue 30: Ray on one machine within 1.3x of the local runner's wall time
TARGET_OVERHEAD_S = 0.3  # issue 30: overhead <= 0.3 s per episode
PROBE = 9  # episodes run one after the other to measure the overhead of each
_SWEEP = """
import json, sys
from vilain_tamp.api import evaluate
settings = json.loads(sys.argv[1])
evaluation = evaluate(settings.pop("out"), interpreters=("rules",), max_cp=0, **settings)
print(json.dumps({"wall_s": evaluation.outcome.wall_s}))
"""


def sweep(out: Path, way: str, workers: int, limit: int | None) -> dict:
    """One sweep in its own process; its wall time and episode figures."""
    shutil.rmtree(out, ignore_errors=True)
    settings = {"out": str(out), "workers": workers, "limit": limit, **WAYS[way]}
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    run = subprocess.run([sys.executable, "-c", _SWEEP, json.dumps(settings)], check=True, capture_output=True,
                         text=True, env=env)
    timing = json.loads(run.stdout.strip().splitlines()[-1])  # the sweep's own wall time
    lines = [json.loads(text) for text in (out / "results.jsonl").read_text(encoding="utf-8").splitlines() if text]
    own = sum(float(line["time"]["total_s"]) for line in lines)
    episodes = len(lines)
    wall = float(timing["wall_s"])
    return {"way": way, "episodes": episodes, "wall_s": wall, "overhead_s": (wall * workers - own) / episodes,
            "episode_s": own / episodes}


def probe(way: str, count: int) -> dict:
    """The overheads of `count` episodes run one after the other on one worker (in this process)."""
    from vilain_tamp.evaluation import SweepGrid, expand
    from vilain_tamp.pipeline.methods import MethodSettings

    tasks = ("pick_and_place", "slice_food")
    jobs = expand(SweepGrid(tasks=tasks, settings=(MethodSettings(),), max_cps=(0,), icls=(0,), limit=count))
    run = _probe_local if way == "local" else _probe_ray
    overheads = [wall - float(outcome.record["time"]["total_s"]) for wall, outcome in run(way, jobs[:count])]
    return {"first_s": overheads[0], "median_s": statistics.median(overheads[1:])}


def _probe_local(way: str, jobs: list) -> list:
    from vilain_tamp.evaluation.runner import WORKER_MODULE
    from vilain_tamp.evaluation.worker import run_job
    from vilain_tamp.workers import fresh_process_pool

    pool = fresh_process_pool(1, len(jobs), WORKER_MODULE)
    try:
        return [_timed(lambda: pool.submit(run_job, job).result()) for job in jobs]
    finally:
        pool.shutdown()


def _probe_ray(way: str, jobs: list) -> list:
    import ray

    from vilain_tamp.evaluation.ray_backend import connected, fresh_episode_task
    from vilain_tamp.evaluation.ray_task import TaskContext
    from vilain_tamp.evaluation.ray_warm import warm_actor_class

    with connected(None, 1):
        if way == "fresh":
            task = fresh_episode_task()
            return [_timed(lambda: ray.get(task.remote(job, TaskContext()))) for job in jobs]
        actor = warm_actor_class(ray).remote(TaskContext())
        return [_timed(lambda: ray.get(actor.run.remote(job))) for job in jobs]


def _timed(call: Callable[[], Any]) -> tuple[float, Any]:
    began = time.perf_counter()
    result = call()
    return time.perf_counter() - began, result


def _probed(way: str) -> dict:
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    run = subprocess.run([sys.executable, __file__, "--probe", way], check=True, capture_output=True, text=True,
                         env=env)
    return dict(json.loads(run.stdout.strip().splitlines()[-1]))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--ways", default="local,warm,fresh", help="comma-separated: local, warm, fresh")
    parser.add_argument("--work", type=Path, default=Path("out/bench-warm-workers"))
    parser.add_argument("--probe", choices=tuple(WAYS), help=argparse.SUPPRESS)  # one probe, in its own process
    add_mode(parser, "the whole packaged benchmark (default: its first 3 problems of each task)")
    args = parser.parse_args(argv)
    if args.probe:
        print(json.dumps(probe(args.probe, PROBE)))
        return 0
    ways = [way for way in args.ways.split(",") if way]
    if any(way not in WAYS for way in ways) or "local" not in ways:
        parser.error(f"--ways: choose among {', '.join(WAYS)}, local among them")
    if importlib.util.find_spec("ray") is None:
        print("ray: not installed (pip install -e '.[ray]'); only the local runner is measured")
        ways = ["local"]
    print(f"environment: {current_environment().describe()}")
    args.work.mkdir(parents=True, exist_ok=True)
    rows = {way: sweep(args.work / way, way, args.workers, None if args.full else 3) for way in ways}
    probes = {way: _probed(way) for way in ways}
    local = rows["local"]
    print(f"\npackaged benchmark{'' if args.full else ' (3 problems a task)'}, {local['episodes']} episodes, "
          f"rules interpreter, N_CP,max 0, {args.workers} workers")
    print(f"{'way':6s} {'wall s':>8s} {'/ local':>8s} {'episode s':>10s} {'overhead s':>11s} "
          f"{'first s':>8s} {'median s':>9s}")
    for row in rows.values():
        probed = probes[row["way"]]
        print(f"{row['way']:6s} {row['wall_s']:8.1f} {row['wall_s'] / local['wall_s']:8.2f} {row['episode_s']:10.3f} "
              f"{row['overhead_s']:11.3f} {probed['first_s']:8.3f} {probed['median_s']:9.3f}")
    print(f"(overhead s: the sweep's mean, start-up included; first s, median s: {PROBE} episodes on one worker, "
          "the first's overhead and the median of the others')")
    differences = {way: record_differences(args.work / "local", args.work / way) for way in ways if way != "local"}
    for way, found in differences.items():
        print(f"records of {way} against local: {'the same' if not found else f'{len(found)} differ'}")
        for line in found[:10]:
            print(f"  {line}")
    measures = [Measure(f"overhead per episode, {way}", probed["median_s"],
                        TARGET_OVERHEAD_S if way != "fresh" else None, note="start-up left out")
                for way, probed in probes.items()]
    measures += [Measure(f"wall time, {way} / local", rows[way]["wall_s"] / local["wall_s"],
                         TARGET_RATIO if way == "warm" else None, unit="x", note="cluster start included")
                 for way in ways if way != "local"]
    print_measures(measures)
    return 1 if any(differences.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
