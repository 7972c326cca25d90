"""Solve every benchmark problem's ground truth with TAMP and store what came out as reference data.

Why: speed work on the motion level (collision fast path, caches) must not change any plan. This
script records, per problem id, the success flag, the symbolic plan, the failure kind/reason, the
search effort (stage attempts, dense replay checks) and a digest of every trajectory waypoint, so
tests/tamp/test_reference_plans.py can re-solve and compare exactly. The data is generated, never
typed by hand: re-run this script only when a behaviour change is intended.

Run: MUJOCO_GL=egl .venv/bin/python scripts/reference_plans.py [--only ID ...] [--out PATH]
(with --only, the other problems' records already in PATH are kept). A problem whose motion search
meets the wall-clock safety limit is refused: its record would depend on the machine.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import time
from pathlib import Path
from typing import Any

import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
from vilain_tamp.benchmark.dataset import BenchmarkProblem, list_problems
from vilain_tamp.contract.budgets import WALL_CLOCK_LIMIT
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, TampResult, solve

DEFAULT_OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "reference_plans.json"


def trajectory_digest(result: TampResult) -> str:
    """SHA-256 of every segment's stage, kind, robot and waypoints (9 decimals): same digest, same motions."""
    digest = hashlib.sha256()
    for segment in result.trajectories:
        digest.update("/".join(segment.stage_path).encode())
        digest.update(f"|{segment.kind}|{segment.robot}|".encode())
        for q in segment.waypoints:
            digest.update(",".join(f"{float(v):.9f}" for v in q).encode())
            digest.update(b";")
        digest.update(b"\n")
    return digest.hexdigest()


def reference_of(result: TampResult) -> dict[str, Any]:
    """The comparable record of one TAMP result (no timings)."""
    feedback = result.feedback
    return {
        "success": result.success,
        "plan": [str(step) for step in result.plan],
        "feedback": None if feedback is None else {"kind": str(feedback.kind), "reason": feedback.reason,
                                                   "failed_step": feedback.failed_step},
        "stage_attempts": result.stats.stage_attempts,
        # the configurations the dense replay covers (each one queried, before the clearance walk)
        "replay_checks": result.stats.replay_covered,
        "segments": len(result.trajectories),
        "waypoints": sum(len(s.waypoints) for s in result.trajectories),
        "trajectory_sha256": trajectory_digest(result),
    }


def solve_problem(problem: BenchmarkProblem, domain: Domain, cache: KitchenCache | None = None) -> TampResult:
    """Solve one problem's ground truth as tests/execution/conftest.py does (seed 0)."""
    return solve(domain, problem.ground_truth(), problem.scene(), TampBudget(seed=0), cache=cache)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="*", default=None,
                        help="problem ids (task/NN) to solve; the other problems' records in --out are kept")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = parser.parse_args(argv)
    domain = load_domain()
    problems = {}
    if args.only and args.out.is_file():  # regenerate these problems only, keep the others' records
        problems = json.loads(args.out.read_text())["problems"]
    solved = 0
    for problem in list_problems():
        if args.only and problem.id not in args.only:
            continue
        began = time.perf_counter()
        result = solve_problem(problem, domain, KitchenCache())
        record = reference_of(result)
        if result.stats.stop_reason == WALL_CLOCK_LIMIT:  # the clock decided: not a reference
            print(f"{problem.id}: the motion search hit its wall-clock safety limit, so what it found depends "
                  "on the machine; nothing written", file=sys.stderr)
            return 1
        problems[problem.id] = record
        solved += 1
        print(f"{problem.id:24s} success={record['success']!s:5s} attempts={record['stage_attempts']} "
              f"{time.perf_counter() - began:6.2f} s", flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    data = {"generated_by": "scripts/reference_plans.py", "budget": "TampBudget(seed=0)", "problems": problems}
    args.out.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    print(f"wrote {len(problems)} problems to {args.out} ({solved} solved now)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
