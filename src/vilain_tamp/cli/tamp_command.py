"""`vilain-tamp tamp PROBLEM --scene SCENE`: task and motion planning for one problem.

Exit codes: 0 a verified plan was found, 1 planning failed (the feedback says why), 2 bad input.
"""

from __future__ import annotations

import argparse
import json

from vilain_tamp import api
from vilain_tamp.cli.arguments import add_motion_budget, output_dir, path_text, problem_source, seed


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "tamp",
        help="plan actions and collision-free motions for a problem in a scene",
        description="Solve a PDDL problem with Fast Downward, then plan the motions of both arms for "
        "every action in the scene. On failure, print the three-level feedback (failed stages, "
        "execution trace, message). Exit 0 on success, 1 on planning failure, 2 on bad input.",
    )
    parser.add_argument("problem", metavar="PROBLEM", type=problem_source,
                        help="a PDDL problem file or a built-in example name")
    parser.add_argument("--scene", required=True, metavar="SCENE", type=path_text,
                        help=f"a scene file or an example scene ({', '.join(api.list_scenes())})")
    parser.add_argument("--domain", metavar="D", type=path_text,
                        help="PDDL domain file (default: the built-in cooking domain)")
    add_motion_budget(parser)
    parser.add_argument("--seed", type=seed, default=0, help="seed of the motion planner")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--trajectories", action="store_true", help="include the joint trajectories in the JSON")
    parser.add_argument("--out", metavar="DIR", type=output_dir,
                        help="write pictures here: snapshots of the failures (PNG, snapshots.json), or a verified "
                             "plan's key frames")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    domain = api.read_domain_argument(args.domain)
    scene = api.load_scene(args.scene)
    source = api.read_problem_source(args.problem)
    result = api.solve(source, scene, domain=domain, seed=args.seed, motion_time_s=args.motion_time,
                       motion_queries=args.motion_queries)
    if args.out:
        from vilain_tamp.cli.report_command import write_tamp_pictures

        write_tamp_pictures(args.out, result, quiet=args.json)
    if args.json:
        print(json.dumps(result.to_dict(with_trajectories=args.trajectories), indent=2))
        return 0 if result.success else 1
    if result.success:
        print(f"verified plan, {len(result.plan)} steps, {len(result.trajectories)} trajectory segments:")
        for i, step in enumerate(result.plan, 1):
            print(f" {i}) {step}")
    else:
        print(result.feedback.render() if result.feedback else "planning failed")
    s = result.stats
    print(f"; task planning {s.task_planning_s:.2f} s, motion planning {s.motion_planning_s:.2f} s")
    return 0 if result.success else 1
