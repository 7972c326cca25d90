"""`vilain-tamp execute`: run a verified plan in MuJoCo physics, observing through the camera.

    vilain-tamp execute EPISODE_DIR [--disturb ...] [--no-adaptive] [--video FILE]
    vilain-tamp execute --task T --problem N [--disturb ...] [--no-adaptive] [--video FILE]

With a task and problem the offline rules pipeline plans first (Algorithm 1, N_CP,max = 3) and
its verified trajectories are executed. An episode directory holds `episode.json` (from `run
--out`); the trajectories file it names (`trajectories.json`) is executed as stored; a record
written before records named one has its plan realised again from its scene with its seed.
Exit codes: 0 the goal holds on the physical end state, 1 planning or execution failed (the
record says why), 2 bad input.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp import api
from vilain_tamp.cli.arguments import count, output_file, path_text, positive, seed
from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.execute_episode import PlanNotRealised, execute_episode

if TYPE_CHECKING:
    from vilain_tamp.execution.records import ExecutionRecord
    from vilain_tamp.pipeline.episode import EpisodeRecord

DISTURB_HELP = ("seeded disturbances, KIND=VALUE,...: pose_noise=M (m, sd of each food's start offset), "
                "obs_noise=M (m, sd of depth noise), slice_shift=M or slice-displacement=M (m the slicing skill pushes "
                "the slices), "
                "grasp_slip=P (probability a grasp slips), move=M (m an object is moved before step move_at=N; "
                "move_object=NAME), move_to=LOCATION (the object is put down on LOCATION instead); hyphens may "
                "stand for underscores")


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "execute", help="execute a verified plan in physics, with observation and adaptive replanning",
        description="Plan (or read an episode), then execute the plan in MuJoCo physics: UR5e arms under "
        "joint position control tracking time-parameterized trajectories, grippers grasping by contact, "
        "the slicing skill as a black box. The camera observes before each action and after each skill; "
        "(A) groups are replanned from the observed state when objects deviate. Success is judged on the "
        "physical end state. Exit 0 on success, 1 on failure, 2 on bad input.")
    parser.add_argument("episode", nargs="?", metavar="EPISODE_DIR", type=path_text,
                        help="a directory with episode.json")
    parser.add_argument("--task", help="benchmark task (plan it with the offline rules pipeline)")
    parser.add_argument("--problem", type=count(1), metavar="N", help="problem number within the task")
    parser.add_argument("--benchmark", metavar="DIR", type=path_text,
                        help="read --task/--problem from this benchmark directory")
    parser.add_argument("--disturb", metavar="KIND=VALUE,...", help=DISTURB_HELP)
    parser.add_argument("--no-adaptive", action="store_true", help="never replan; execute the plan as verified")
    parser.add_argument("--video", metavar="FILE", type=output_file,
                        help="write a video of the execution (MP4, or GIF for .gif)")
    parser.add_argument("--fps", type=positive(1000), default=10.0,
                        help="video frames per simulated second (default 10)")
    parser.add_argument("--seed", type=seed, default=0, help="seed of the planner and the disturbances")
    parser.add_argument("--out", metavar="FILE", type=path_text, help="write the execution record as JSON")
    parser.add_argument("--json", action="store_true", help="print the execution record as JSON")
    parser.set_defaults(func=run)


def _plan(args: argparse.Namespace) -> tuple[EpisodeRecord | None, Path | None, str]:
    """(episode record or None, where its record file is, where it came from) -- or an InputError."""
    if args.episode:
        if args.task or args.problem is not None:
            raise InputError("give either EPISODE_DIR or --task/--problem, not both")
        record, path = api.read_episode_record(args.episode)
        return record, path, str(path)
    if not args.task or args.problem is None:
        raise InputError("say what to execute: EPISODE_DIR, or --task TASK --problem N")
    record = api.run_episode(task=args.task, number=args.problem, benchmark=args.benchmark, max_cp=3, seed=args.seed)
    source = record.scene_source or f"{args.task}/{args.problem}"  # a benchmark episode always names its source
    return record if record.success else None, None, source


def run(args: argparse.Namespace) -> int:
    api.read_disturbances(args.disturb)  # bad input is refused before anything is planned
    if not args.fps > 0 or args.fps > 1000:
        raise InputError(f"--fps must be a positive number up to 1000, got {args.fps}")
    if args.seed < 0:
        raise InputError(f"--seed: expected a non-negative integer, got {args.seed}")
    episode, path, source = _plan(args)
    if episode is None:
        print(f"{source}: planning found no verified plan; nothing to execute")
        return 1
    try:
        record = execute_episode(episode, disturb=args.disturb, adaptive=not args.no_adaptive, seed=args.seed,
                                 video=args.video, fps=args.fps, source=source, record_path=path,
                                 benchmark=None if args.episode else args.benchmark)
    except PlanNotRealised as why:
        print(why)
        return 1
    data = record.to_dict()
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print_execution(record, source)
    return 0 if record.success else 1


def print_execution(record: ExecutionRecord, source: str) -> None:
    """The execution record in a few lines (what `execute` prints)."""
    print(f"{source}: executed in physics ({'adaptive' if record.adaptive else 'as verified, no replanning'})")
    for line in record.segments:
        print(f"  {line}")
    for event in record.disturbance_events:
        print(f"  disturbance: {event.kind} {event.name} {event.values}")
    for replan in record.replans:
        moved = ", ".join(f"{d.name} {100 * d.distance_m:.1f} cm" for d in replan.deviations)
        print(f"  replan before step {replan.before_position} ({moved}): {'ok' if replan.success else 'failed'} "
              f"in {replan.wall_s:.2f} s")
    for grasp in record.grasps:
        print(f"  step {grasp.position}: {grasp.robot} {grasp.event} {grasp.name}: fingers "
              f"{'both' if grasp.left_touch and grasp.right_touch else 'not both'} touching, weld assist "
              f"{'on' if grasp.assist else 'off'}{', slipped' if grasp.slip else ''}")
    for failure in record.failures:
        print(f"  execution_failure ({failure.reason}) at step {failure.position} {failure.action}")
    if record.feedback:  # the first failure in the three feedback levels
        print("    " + record.feedback.render().replace("\n", "\n    "))
    for goal in record.goal:
        verdict = {True: "holds", False: "does not hold", None: "not observable"}[goal["holds"]]
        print(f"  goal {goal['goal']} {verdict} on the physical end state: {goal['observed']}")
    perception = record.perception_error()
    print(f"success: {'yes' if record.success else 'no'}; {record.sim_time_s:.1f} simulated s in "
          f"{record.wall_time_s:.1f} s; {len(record.observations)} observations (median error "
          f"{1000 * perception['median_m']:.1f} mm)" + (f"; video {record.video}" if record.video else ""))
