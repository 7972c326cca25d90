"""Start-up against issue 16's targets: `vilain-tamp --help` and a whole `run` process. Medians.

Each measurement is a fresh process started the way a user starts it (the installed console
script), timed from spawn to exit: interpreter start, imports, the work, shutdown. `--help` must
not import MuJoCo, OMPL, unified-planning or the model client; `run --task pick_and_place
--problem 1` reads the instruction, writes and solves the PDDL problem and verifies the motions.
Also printed: which of the heavy modules `--help` imported (none, if start-up is lazy).

Run: .venv/bin/python benchmarks/startup.py [--repeat N] [--full]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_mode import add_mode  # benchmarks/bench_mode.py

from vilain_tamp.contract.environment_probe import current_environment

TARGET_HELP_S = 0.3
TARGET_RUN_S = 0.8
HEAVY = ("mujoco", "ompl", "unified_planning", "openai")


def _cli() -> list[str]:
    script = Path(sys.executable).with_name("vilain-tamp")
    return [str(script)] if script.exists() else [sys.executable, "-m", "vilain_tamp"]


def _time(command: list[str], repeat: int, cwd: str) -> list[float]:
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    times = []
    for _ in range(repeat):
        began = time.perf_counter()
        done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
        times.append(time.perf_counter() - began)
        if done.returncode != 0:
            raise SystemExit(f"{' '.join(command)} exited {done.returncode}: {done.stderr.strip()[-400:]}")
    return times


def _heavy_imports_of_help() -> list[str]:
    probe = ("import sys, runpy; sys.argv = ['vilain-tamp', '--help']\n"
             "try:\n    runpy.run_module('vilain_tamp', run_name='__main__')\nexcept SystemExit:\n    pass\n"
             f"print('HEAVY:' + ','.join(m for m in {HEAVY!r} if m in sys.modules))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    marks = [line for line in done.stdout.splitlines() if line.startswith("HEAVY:")]
    if not marks:
        raise SystemExit(f"the --help probe printed no module list: {done.stderr.strip()[-400:]}")
    return [m for m in marks[-1][len("HEAVY:"):].split(",") if m]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9, help="processes per measurement (median taken)")
    add_mode(parser, "--repeat processes per measurement (default 9; 5 without --full)")
    args = parser.parse_args(argv)
    print(f"environment: {current_environment().describe()}")
    repeat = args.repeat if args.full else 5
    cli = _cli()
    with tempfile.TemporaryDirectory(prefix="vilain-startup-") as scratch:
        _time(cli + ["--help"], 1, scratch)  # warm the file cache
        help_times = _time(cli + ["--help"], repeat, scratch)
        run_times = _time(cli + ["run", "--task", "pick_and_place", "--problem", "1"], repeat, scratch)
    heavy = _heavy_imports_of_help()
    print(f"{'measure':44s} {'median':>10s} {'target':>10s}")
    print(f"{'vilain-tamp --help (whole process)':44s} {statistics.median(help_times):9.3f}s {TARGET_HELP_S:9.3f}s"
          f"  (min {min(help_times):.3f}, max {max(help_times):.3f}, n={repeat})")
    print(f"{'vilain-tamp run pick_and_place 1 (process)':44s} {statistics.median(run_times):9.3f}s {TARGET_RUN_S:9.3f}s"
          f"  (min {min(run_times):.3f}, max {max(run_times):.3f}, n={repeat})")
    print(f"heavy modules imported by --help: {', '.join(heavy) if heavy else 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
