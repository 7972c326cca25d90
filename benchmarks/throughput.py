"""Sweep throughput on a generated set: episodes per minute with the local runner and with Ray.

Generates N problems (`vilain-tamp dataset generate`, kept under --work and reused when the
same parameters were generated before), then sweeps them with `eval --interpreter rules
--max-cp 3` once per backend: the local process pool, and Ray on a local cluster of the same
number of workers (skipped, and said so, when the `ray` extra is not installed). For each it
prints the wall time, episodes per minute and the overhead per episode: what a worker spends on
an episode beyond the episode's own time (`time.total_s` in results.jsonl), i.e.
(wall × workers − Σ episode time) / episodes — process start-up, imports, the driver's writing,
the backend's scheduling.

Run: MUJOCO_GL=egl .venv/bin/python benchmarks/throughput.py [--n 200] [--task pick_and_place]
     [--workers 2] [--full] [--work DIR] [--backends local,ray]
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

from bench_mode import Measure, add_mode, print_measures  # benchmarks/bench_mode.py

from vilain_tamp.contract.environment_probe import current_environment

CLI = [sys.executable, "-m", "vilain_tamp"]


def _run(args: list[str]) -> float:
    """Run a vilain-tamp command to completion (its output to stderr); its wall time in seconds."""
    began = time.perf_counter()
    subprocess.run(CLI + args, check=True, stdout=sys.stderr, env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")})
    return time.perf_counter() - began


def generated(work: Path, task: str, n: int, seed: int, workers: int) -> tuple[Path, float | None]:
    """The generated set for (task, n, seed): reused when present, else generated (and timed)."""
    out = work / f"gen-{task}-{n}-{seed}"
    if (out / f"generate_report_{task}.json").is_file():
        return out, None
    shutil.rmtree(out, ignore_errors=True)
    wall = _run(["dataset", "generate", "--task", task, "--n", str(n), "--seed", str(seed), "--workers", str(workers),
                 "--out", str(out)])
    return out, wall


def sweep(benchmark: Path, out: Path, backend: str, workers: int) -> dict:
    """One timed sweep; its figures from results.jsonl."""
    shutil.rmtree(out, ignore_errors=True)
    extra = [] if backend == "local" else ["--backend", backend]
    wall = _run(["eval", "--benchmark", str(benchmark), "--interpreter", "rules", "--max-cp", "3", "--workers",
                 str(workers), "--no-progress", "--out", str(out), *extra])
    lines = [json.loads(text) for text in (out / "results.jsonl").read_text(encoding="utf-8").splitlines() if text]
    own = sum(float(line["time"]["total_s"]) for line in lines)
    episodes = len(lines)
    return {"backend": backend, "episodes": episodes, "wall_s": wall, "per_minute": 60.0 * episodes / wall,
            "episode_s": own / episodes, "overhead_s": (wall * workers - own) / episodes,
            "episode_median_s": statistics.median(float(line["time"]["total_s"]) for line in lines),
            "success": sum(1 for line in lines if line["success"]) / episodes}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=200, help="problems to generate and sweep (default 200; docs/ray.md quotes --n 1000)")
    parser.add_argument("--task", default="pick_and_place")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--backends", default="local,ray")
    parser.add_argument("--work", type=Path, default=Path("out/bench-throughput"))
    add_mode(parser, "--n problems (default: 40)")
    args = parser.parse_args(argv)
    print(f"environment: {current_environment().describe()}")
    n = args.n if args.full else 40
    args.work.mkdir(parents=True, exist_ok=True)
    benchmark, generate_s = generated(args.work, args.task, n, args.seed, args.workers)
    rows = []
    for backend in [b for b in args.backends.split(",") if b]:
        if backend == "ray" and importlib.util.find_spec("ray") is None:
            print("ray: not installed (pip install -e '.[ray]'); skipped")
            continue
        rows.append(sweep(benchmark, args.work / f"sweep-{backend}", backend, args.workers))
    print(f"\n{n} generated {args.task} problems (seed {args.seed}), {args.workers} workers, rules interpreter, N_CP,max 3")
    if generate_s is not None:
        print(f"generation (labelling included): {generate_s:.1f} s, {60.0 * n / generate_s:.1f} problems/min")
    print(f"{'backend':8s} {'episodes':>8s} {'wall s':>8s} {'ep/min':>8s} {'episode s':>10s} {'overhead s':>11s} {'success':>8s}")
    for row in rows:
        print(f"{row['backend']:8s} {row['episodes']:8d} {row['wall_s']:8.1f} {row['per_minute']:8.1f} "
              f"{row['episode_s']:10.3f} {row['overhead_s']:11.3f} {100 * row['success']:7.1f}%")
    if len(rows) == 2:
        print(f"ray / local wall: {rows[1]['wall_s'] / rows[0]['wall_s']:.2f}")
    print_measures([  # throughput has no target of its own; an episode's is issue 30's 3 s at the longest
        *(Measure(f"episode, {row['backend']}", row["episode_median_s"], None) for row in rows),
        *(Measure(f"overhead per episode, {row['backend']} (a mean)", row["overhead_s"], None) for row in rows),
    ])
    return 0


if __name__ == "__main__":
    sys.exit(main())
