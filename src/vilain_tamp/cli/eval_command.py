"""`vilain-tamp eval`: sweep the benchmark, log every episode, write summary.json, report.md and index.html."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp.cli.arguments import (
    MAX_ROUNDS,
    MAX_SEED,
    add_motion_budget,
    count,
    counts,
    input_file,
    output_dir,
    path_text,
    seed,
)
from vilain_tamp.cli.episode_commands import (
    add_model_arguments,
    add_pose_arguments,
    add_protocol_argument,
    method_settings,
)
from vilain_tamp.errors import InputError

if TYPE_CHECKING:
    from vilain_tamp.evaluation.execution_sweep import ExecutionSweep
    from vilain_tamp.evaluation.grid import SweepGrid

MAX_LISTED = 10  # failures and skipped lines printed one per line, then a count
MAX_SAMPLES = 10_000
MAX_WORKERS = 1_024


def _names(text: str) -> list[str]:
    return list(dict.fromkeys(item.strip() for item in text.split(",") if item.strip()))


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "eval", help="run a benchmark sweep and write results.jsonl, summary.json, report.md and index.html",
        description="Run the cross product tasks × problems × methods × N_CP,max × ICL × samples, one fresh "
        "process per episode. Each finished episode is appended to DIR/results.jsonl at once (its full record "
        "goes to DIR/episodes/), so an interrupted sweep continues with --resume. At the end DIR/summary.json "
        "and DIR/report.md (with PNG figures) are rebuilt from results.jsonl; --report-only rebuilds them alone. "
        "DIR/index.html, a page with the report and a sortable, filterable row per episode linking to its record (or "
        "its page when one was written beside it), is written with them. One sweep at a time per DIR: a second exits "
        "2 naming the PID of the first (DIR/.lock). --resume moves lines "
        "of results.jsonl that do not read (a write cut short by a kill) to results.jsonl.torn, and refuses (exit 2) "
        "when the environment differs from the sweep's in what decides results (DIR/environment.json: the code, "
        "Python, MuJoCo, OMPL, Fast Downward, unified-planning, numpy, openai; not the platform or CPU).",
        conflict_handler="resolve")
    sweep = parser.add_argument_group("the sweep")
    sweep.add_argument("--tasks", default="all", help="comma-separated benchmark tasks, or all (default)")
    sweep.add_argument("--benchmark", metavar="DIR", type=path_text,
                       help="sweep this benchmark directory (e.g. written by `dataset import`) instead of the packaged "
                       "one; with --tasks all, the tasks it has problems for")
    sweep.add_argument("--methods", default="vilain-tamp",
                       help="comma-separated: vilain-tamp, baseline (default vilain-tamp)")
    sweep.add_argument("--interpreter", default="rules",
                       help="rules (offline, default) or vilain (a model); comma-separated for both")
    sweep.add_argument("--max-cp", type=counts(0, MAX_ROUNDS), default="0,1,3", metavar="N,..",
                       help="values of N_CP,max (default 0,1,3)")
    sweep.add_argument("--samples", type=count(1, MAX_SAMPLES), default=1, metavar="K",
                       help="samples per problem: sample k uses seed S+k (and, with the rules interpreter, "
                       "the k-th wording of the instruction: the instruction, then its paraphrases)")
    sweep.add_argument("--seed", type=seed, default=0, metavar="S", help="seed of sample 0 (default 0)")
    sweep.add_argument("--workers", type=count(1, MAX_WORKERS), metavar="W",
                       help="episodes at once (default: the CPUs available; on a joined Ray cluster, all of its)")
    sweep.add_argument("--backend", choices=("local", "ray"), default="local",
                       help="where the episodes run: local processes (default), or Ray tasks (needs the ray extra, "
                       "pip install 'vilain-tamp[ray]'; docs/ray.md); the results are the same")
    sweep.add_argument("--address", metavar="ADDR",
                       help="with --backend ray: the Ray cluster to run on (auto, HOST:PORT or ray://HOST:PORT); "
                       "without it a local cluster on 127.0.0.1 is started for the sweep")
    sweep.add_argument("--ray-workers", choices=("warm", "fresh"),
                       help="with --backend ray: warm (default) keeps one long-lived worker per CPU, each forking a "
                       "fresh process per episode from a warm fork server; fresh starts a new Ray worker per "
                       "episode (each imports everything cold); every episode runs in a fresh process either way")
    add_motion_budget(sweep, "each motion planning attempt")
    add_pose_arguments(sweep)  # one poses setting per sweep (DIR/poses.json): compare two sweeps
    add_protocol_argument(sweep)  # one protocol per sweep (DIR/protocol.json), as the poses
    sweep.add_argument("--from-recorded-failures", action="store_true",
                       help="run each problem that has recorded wrong interpretations (an imported dataset's "
                       "failure_problems/, see `dataset show`) once from each of them instead of from the "
                       "interpreter's own problem: the report counts how many corrective planning repairs")
    sweep.add_argument("--limit", type=count(1), help=argparse.SUPPRESS)  # first N problems per task (tests)
    sweep.add_argument("--problems", type=counts(1), help=argparse.SUPPRESS)  # these problems only (tests)
    execution = parser.add_argument_group("execution in physics")
    execution.add_argument("--execute", action="store_true",
                           help="execute each verified plan in MuJoCo physics from its stored trajectories, in every "
                           "mode of --execution-modes and every --disturb setting; results.jsonl, summary.json and "
                           "the report gain execution success, replans and execution time")
    execution.add_argument("--execution-modes", default="adaptive,open-loop", metavar="MODE,..",
                           help="with --execute: adaptive (replan from the observed state), open-loop (the plan as "
                           "verified), or both (default)")
    execution.add_argument("--disturb", metavar="KIND=VALUE,...",
                           help="with --execute: seeded disturbances as for `vilain-tamp execute` (e.g. "
                           "slice-displacement=0.04); one kind may list several sizes, slice_shift=0,0.02,0.04, one "
                           "setting each (the report's figure plots success against the size)")
    output = parser.add_argument_group("output")
    output.add_argument("--out", required=True, metavar="DIR", type=output_dir,
                        help="where results.jsonl, episodes/, summary.json and report.md go")
    output.add_argument("--resume", action="store_true", help="skip the episodes already in DIR/results.jsonl")
    output.add_argument("--allow-environment-change", action="store_true",
                        help="with --resume: go on although this environment differs from the sweep's "
                        "(DIR/environment.json) in the code, Python or an engine's version; summary.json then "
                        "lists both")
    output.add_argument("--report-only", action="store_true",
                        help="only rebuild summary.json, report.md and index.html from DIR/results.jsonl")
    output.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_model_arguments(parser)
    sweep.add_argument("--icl", type=counts(0, MAX_ROUNDS), default="0", metavar="N,..",  # replaces run's single --icl
                       help="numbers of in-context examples (default 0; used by model methods)")
    sweep.add_argument("--models", metavar="NAME,..",
                       help="a model study: these model names at the one endpoint (with [[models]] entries of "
                       "--model-config, those too); each is its own setting in results.jsonl, summary and report")
    output.add_argument("--prices", metavar="FILE", type=input_file,
                        help="JSON price table, model → {\"input\": $, \"output\": $} per million tokens: the cost goes "
                        "in summary.json and the report (kept as DIR/prices.json)")
    parser.set_defaults(func=run_eval)


def _grid(args: argparse.Namespace) -> "SweepGrid":
    from vilain_tamp.api.sweeps import sweep_methods, sweep_tasks
    from vilain_tamp.evaluation.availability import split_runnable
    from vilain_tamp.evaluation.grid import SweepGrid

    tasks, benchmark = sweep_tasks(args.tasks, args.benchmark)
    pairs = sweep_methods(args.methods, args.interpreter)
    if args.from_recorded_failures and any(method == "baseline" for method, _ in pairs):
        raise InputError("--from-recorded-failures starts corrective planning from a recorded problem: the baseline "
                         "writes plans, not problems (use --methods vilain-tamp)")
    if args.seed + args.samples - 1 > MAX_SEED:
        raise InputError(f"--seed: sample k runs with seed {args.seed}+k, which passes {MAX_SEED} with --samples "
                         f"{args.samples}: choose a smaller --seed")
    base = argparse.Namespace(**{**vars(args), "icl": 0})
    candidates = [method_settings(base, interpreter=i, method=m) for m, i in pairs]
    candidates = _studied(args, candidates)
    runnable, refused = split_runnable(candidates)
    if not runnable:
        if len(refused) == 1:
            raise InputError(refused[0].line())
        for refusal in refused:
            print(f"vilain-tamp eval: {refusal.line()}", file=sys.stderr)
        raise InputError("none of the requested methods can run")
    for refusal in refused:
        print(f"vilain-tamp eval: {refusal.line()}; running the others", file=sys.stderr)
    return SweepGrid(tasks=tasks, settings=tuple(runnable), max_cps=args.max_cp, icls=args.icl,
                     samples=args.samples, seed=args.seed, limit=args.limit, problems=args.problems,
                     motion_time_s=args.motion_time, motion_queries=args.motion_queries, benchmark=benchmark,
                     execution=_execution(args), from_recorded_failures=args.from_recorded_failures)


def _studied(args: argparse.Namespace, candidates: list) -> list:
    """One setting per model studied (--models, [[models]]), all sharing the sweep's endpoint limits."""
    from dataclasses import replace

    from vilain_tamp.evaluation.model_study import study_variants

    explicit = method_settings(argparse.Namespace(**{**vars(args), "icl": 0}), interpreter="vilain",
                               method="vilain-tamp").model_flags
    variants = study_variants(candidates, _names(args.models or ""), explicit)
    return [replace(s, limits_dir=str(Path(args.out) / ".limits")) for s in variants]


def _execution(args: argparse.Namespace) -> ExecutionSweep | None:
    """The executions after each verified plan (None without --execute); bad flags are InputErrors."""
    from vilain_tamp.evaluation.execution_sweep import ExecutionSweep, parse_disturb_sweep, parse_modes

    if not args.execute:
        if args.disturb or args.execution_modes != "adaptive,open-loop":
            raise InputError("--disturb and --execution-modes need --execute")
        return None
    return ExecutionSweep(parse_modes(args.execution_modes), parse_disturb_sweep(args.disturb))


def _print_listed(messages: list[str], what: str) -> None:
    for message in messages[:MAX_LISTED]:
        print(f"vilain-tamp eval: {message}", file=sys.stderr)
    if len(messages) > MAX_LISTED:
        print(f"vilain-tamp eval: ... and {len(messages) - MAX_LISTED} more {what}", file=sys.stderr)


def _rebuild(out: Path, benchmark: str | None) -> None:
    from vilain_tamp.evaluation.labels import cp_label, task_label
    from vilain_tamp.evaluation.outputs import rebuild

    outputs = rebuild(out, benchmark=benchmark)
    _print_listed([s.message(out / "results.jsonl") for s in outputs.skipped], "unreadable lines skipped")
    for row in outputs.summary.rows:
        print(f"{task_label(row.task):22s} {row.method:12s} {row.interpreter:7s} {cp_label(row.max_cp):10s} "
              f"ICL={row.icl}  n={row.n:<4d} success {100 * row.success_rate:5.1f}%  "
              f"#TP {row.tp_mean:.2f}  #MP {row.mp_mean:.2f}  time {row.time_mean_s:.2f} ± {row.time_sd_s:.2f} s")
    for row in outputs.summary.overall_rows():
        if row.instruction_reading:  # misreads apart from refusals, over every wording and the paraphrases
            read = row.instruction_reading
            paraphrased = row.paraphrase_reading
            also = (f" (paraphrases: {paraphrased['right']} right, {paraphrased['refused']} refused, "
                    f"{paraphrased['wrong']} misread)" if paraphrased else "")
            print(f"instructions {row.method:12s} {row.interpreter:7s} {cp_label(row.max_cp):10s} ICL={row.icl}  "
                  f"{read['right']} read right, {read['refused']} refused, {read['wrong']} misread{also}")
    for executed in outputs.summary.execution:
        if executed.task == "overall":
            recovered = (f"  recovered {executed.recovered}/{executed.open_loop_failures}"
                         if executed.recovered is not None else "")
            print(f"execution {executed.mode:9s} {cp_label(executed.max_cp):10s} {executed.disturb:18s} "
                  f"executed {executed.executed}/{executed.n}"
                  f"  success {100 * executed.success_rate:5.1f}%  replans {executed.replans_mean:.2f}  "
                  f"{executed.wall_time_mean_s:.1f} s wall ({executed.sim_time_mean_s:.1f} s simulated){recovered}")
    if any(labelled.label != "feasible" for labelled in outputs.summary.labels):  # more than feasible problems
        for labelled in outputs.summary.labels:
            false_plans = f", {labelled.false_plans} false plans" if labelled.label == "infeasible" else ""
            print(f"label {labelled.label:16s} {labelled.method:12s} {labelled.interpreter:7s} "
                  f"{cp_label(labelled.max_cp):10s} "
                  f"ICL={labelled.icl}  n={labelled.n:<4d} correct {100 * labelled.correct_rate:5.1f}%{false_plans}"
                  + (f"  ({labelled.model})" if labelled.model else ""))
    errors = sum(row.errors for row in outputs.summary.overall_rows())
    if errors:
        print(f"note: {errors} episodes ended early with an input or model error; they count as failures "
              f"(their records in {out / 'episodes'} say why)")
    from vilain_tamp.pages.sweep_episodes import write_sweep_pages  # after the report: the page shows it

    page = write_sweep_pages(out)
    print(f"wrote {outputs.summary_path}, {outputs.report_path} and {page} ({outputs.summary.episodes} episodes)")


def run_eval(args: argparse.Namespace) -> int:
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out: {out} is a file, not a directory")
    from vilain_tamp.evaluation.results_file import SweepLock
    from vilain_tamp.evaluation.runner import check_backend

    check_backend(args.backend, args.address, args.ray_workers)

    try:
        if args.prices:  # kept beside the results, so every rebuild of the report prices the same way
            from vilain_tamp.evaluation.prices import install_prices

            install_prices(out, args.prices)
        if args.report_only:
            if not (out / "results.jsonl").is_file():
                raise InputError(f"no results.jsonl in {out}: run the sweep first")
            with SweepLock(out):  # not while a sweep writes there
                _rebuild(out, args.benchmark)
            return 0
        return _eval(args, out)
    except OSError as error:  # a full disk, a read-only or vanished directory
        raise InputError(f"cannot use {error.filename or out}: {error.strerror or error}") from None


def _eval(args: argparse.Namespace, out: Path) -> int:
    from vilain_tamp.evaluation.grid import expand, refuse_unservable
    from vilain_tamp.evaluation.results_file import SweepLock
    from vilain_tamp.evaluation.runner import default_workers

    if args.backend == "ray":  # before anything is written
        from vilain_tamp.evaluation.ray_backend import check_address, require_ray

        require_ray()
        if args.address is not None:
            check_address(args.address)
    grid = _grid(args)
    jobs = expand(grid)
    if not jobs and args.from_recorded_failures:
        raise InputError("no problem of the tasks swept has recorded failures (they come with an imported dataset's "
                         "failure_problems/: `vilain-tamp dataset import`, then --benchmark DIR)")
    if not jobs:
        raise InputError("the sweep has no episodes")
    refuse_unservable(jobs)
    workers = args.workers if args.backend == "ray" else args.workers or default_workers()  # Ray: the cluster's
    with SweepLock(out):  # held through the rebuild; run_sweep takes it too (re-entrant)
        _pin_poses(args, out)
        return _sweep(args, out, jobs, workers, grid.benchmark)


def _pin_poses(args: argparse.Namespace, out: Path) -> None:
    """A sweep plans on one kind of poses, asks its model one way and runs one protocol:
    DIR/poses.json, DIR/asking.json and DIR/protocol.json say which, and a resume must ask the same."""
    from vilain_tamp.evaluation.sweep_pins import pin_sweep

    pin_sweep(out, resume=args.resume, poses=args.poses, box_noise=args.box_noise, observation=args.observation,
              prompt_style=args.prompt_style, box_format=args.box_format, protocol=args.protocol,
              from_recorded_failures=args.from_recorded_failures, icl_source=args.icl_source)


def _sweep(args: argparse.Namespace, out: Path, jobs: list, workers: int | None, benchmark: str | None) -> int:
    from vilain_tamp.evaluation.results_file import TORN_SUFFIX
    from vilain_tamp.evaluation.runner import run_sweep

    try:
        outcome = run_sweep(jobs, out, workers=workers, resume=args.resume, show_progress=not args.no_progress,
                            backend=args.backend, address=args.address, ray_workers=args.ray_workers,
                            allow_environment_change=args.allow_environment_change)
    except KeyboardInterrupt:
        import gc

        gc.collect()  # release the pool's semaphores now: the CLI may leave through os._exit
        print(f"vilain-tamp eval: interrupted; finished episodes are in {out / 'results.jsonl'}: "
              "rerun with --resume to continue", file=sys.stderr)
        return 130
    if outcome.environment_note:
        print(f"vilain-tamp eval: note: {outcome.environment_note}", file=sys.stderr)
    results = out / "results.jsonl"
    _print_listed([s.message(results, f"moved to {results}{TORN_SUFFIX}") for s in outcome.moved_aside],
                  "unreadable lines moved aside")
    _print_listed([f"{key.slug()}: not recorded: {message}" for key, message in outcome.failed], "episodes not recorded")
    ran = outcome.planned - outcome.already_done
    print(f"ran {ran} of {outcome.planned} episodes ({outcome.already_done} already recorded) {outcome.ran_on} "
          f"in {outcome.wall_s:.1f} s")
    _rebuild(out, benchmark)
    if outcome.failed:
        print(f"vilain-tamp eval: {len(outcome.failed)} episodes could not run; rerun with --resume to retry them",
              file=sys.stderr)
        return 1
    return 0
