"""`vilain-tamp run` and `vilain-tamp demo`: one episode of Algorithm 1, offline by default."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from vilain_tamp import api
from vilain_tamp.cli.arguments import (
    MAX_ROUNDS,
    add_motion_budget,
    count,
    input_file,
    output_dir,
    output_file,
    path_text,
    positive,
    seconds,
    seed,
)
from vilain_tamp.cli.model_flags import add_sampling_arguments, sampling_flags
from vilain_tamp.errors import InputError
from vilain_tamp.pipeline.episode import Attempt, EpisodeRecord, EpisodeSpec
from vilain_tamp.pipeline.methods import INTERPRETERS, METHODS, MethodSettings

if TYPE_CHECKING:
    from vilain_tamp.api.budgets import TampBudget
    from vilain_tamp.pipeline.execution_loop import ExecutionRound

DEMO_TASK, DEMO_PROBLEM = "slice_and_serve", 6


def add_model_arguments(parser: argparse.ArgumentParser) -> None:
    """Flags that select and reach a model (shared with `eval`)."""
    group = parser.add_argument_group("model (for --interpreter vilain and --method baseline)")
    group.add_argument("--model", help="model name, e.g. gpt-4o (default from the config file or gpt-4o)")
    group.add_argument("--base-url", help="OpenAI-compatible endpoint (default: $OPENAI_BASE_URL)")
    group.add_argument("--api-key-env",
                       help="name of the environment variable holding the key (default OPENAI_API_KEY)")
    group.add_argument("--detector-model", help="model for the object estimator (default: --model)")
    group.add_argument("--detector-base-url", help="endpoint of the detector model (default: --base-url)")
    group.add_argument("--model-config", metavar="FILE", type=input_file,
                       help="TOML file with [model] and [detector] tables")
    group.add_argument("--cache-dir", default=".vilain-cache", type=path_text,
                       help="on-disk response cache (default .vilain-cache)")
    group.add_argument("--no-cache", action="store_true", help="do not read or write the response cache")
    group.add_argument("--record", metavar="CASSETTE", type=output_file,
                       help="record every model call to this cassette")
    group.add_argument("--replay", metavar="CASSETTE", type=input_file,
                       help="answer model calls from this cassette, offline")
    group.add_argument("--icl", type=count(0, MAX_ROUNDS), default=0, metavar="N",
                       help="in-context examples from other problems of the task")
    group.add_argument("--icl-source", default="same", metavar="same|other|TASK",
                       help="where the in-context examples come from: other problems of the same task (default), "
                            "problems of the other tasks (in turn), or the problems of the task named")
    group.add_argument("--model-timeout", type=seconds, metavar="S",
                       help="model time one episode may spend in all, retries and waits included (default 600;"
                            " episode_model_time_s in the config file); the episode then ends model_unavailable")
    add_sampling_arguments(group)
    group.add_argument("--observation", choices=("photo", "render"),
                       help="what the model is shown: the problem's own photo (the default where it has one: an "
                            "imported problem of the authors' dataset) or the rendered scene (the default otherwise)")
    group.add_argument("--prompt-style", choices=("project", "authors"), default="project",
                       help="ask as this project does (the answer only) or as the authors' prompts do (reasoning "
                            "first, the actions as PDDL, the fixed objects' boxes; the last PDDL block is read)")
    group.add_argument("--box-format", choices=("normalised", "qwen", "auto"),
                       help="the detector's answer: boxes normalised to 0..1, Qwen2.5-VL's bbox_2d in pixels, or "
                            "either (default: qwen with --prompt-style authors, else normalised)")


def method_settings(args: argparse.Namespace, interpreter: str | None = None, method: str | None = None) -> MethodSettings:
    def given(**values):
        return {k: v for k, v in values.items() if v is not None}

    return MethodSettings(
        method=method or args.method,
        interpreter=interpreter or args.interpreter,
        icl=args.icl,
        model_flags=given(model=args.model, base_url=args.base_url, api_key_env=args.api_key_env,
                          episode_model_time_s=getattr(args, "model_timeout", None), **sampling_flags(args)),
        detector_flags=given(model=args.detector_model, base_url=args.detector_base_url),
        config_file=args.model_config,
        cache_dir=None if args.no_cache else args.cache_dir,
        record=args.record,
        replay=args.replay,
        poses=getattr(args, "poses", None) or "truth",
        box_noise=getattr(args, "box_noise", None) or 0.0,
        observation=getattr(args, "observation", None),
        prompt_style=getattr(args, "prompt_style", None) or "project",
        box_format=getattr(args, "box_format", None),
        protocol=getattr(args, "protocol", None) or "robust",
        icl_source=getattr(args, "icl_source", None) or "same",
    )


def add_protocol_argument(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """--protocol (run and eval): Algorithm 1 as the paper wrote it, or the robust loop."""
    from vilain_tamp.pipeline.protocol import DEFAULT_PROTOCOL, PROTOCOLS

    parser.add_argument("--protocol", choices=tuple(PROTOCOLS), default=DEFAULT_PROTOCOL,
                        help="how corrective planning runs: " + "; ".join(
                            f"{name}{' (default)' if name == DEFAULT_PROTOCOL else ''}: {p.description}"
                            for name, p in PROTOCOLS.items()))


def register(subparsers: argparse._SubParsersAction) -> None:
    run = subparsers.add_parser(
        "run", help="run one episode (interpret, plan, correct) on a benchmark problem or a scene",
        description="Run Algorithm 1 of the paper once: the interpreter writes a PDDL problem, TAMP plans "
        "it, and failures go back to the interpreter for up to --max-cp revisions. Exit 0 on success, "
        "1 when no verified plan reaching the goal was found, 2 on bad input.")
    where = run.add_argument_group("what to solve (a benchmark problem, or a scene and an instruction)")
    where.add_argument("--task", help="benchmark task (see `vilain-tamp dataset list`)")
    where.add_argument("--problem", type=count(1), metavar="N", help="problem number within the task")
    where.add_argument("--benchmark", metavar="DIR", type=path_text,
                       help="read --task/--problem from this benchmark directory (e.g. written by `dataset import`)")
    where.add_argument("--scene", type=path_text,
                       help="a scene file or example scene name, instead of --task/--problem")
    where.add_argument("--instruction", help="the instruction (default: the problem's own)")
    where.add_argument("--paraphrase", type=count(1), metavar="K", help="use the problem's K-th paraphrase (from 1)")
    where.add_argument("--robots", help="comma-separated arms the task may use (default: both, or the problem's)")
    run.add_argument("--interpreter", choices=INTERPRETERS, default="rules", help="rules (offline) or vilain (a model)")
    run.add_argument("--method", choices=METHODS, default="vilain-tamp",
                     help="vilain-tamp or the VLM-as-a-planner baseline")
    run.add_argument("--max-cp", type=count(0, MAX_ROUNDS), default=3, metavar="N",
                     help="corrective planning rounds N_CP,max (default 3)")
    run.add_argument("--seed", type=seed, default=0, help="seed of the motion planner")
    add_protocol_argument(run)
    run.add_argument("--initial-problem", metavar="FILE", type=input_file,
                     help="start corrective planning from this PDDL problem instead of interpreting the "
                          "instruction (a recorded wrong interpretation, say: see `dataset show`)")
    add_motion_budget(run, "each motion planning attempt")
    run.add_argument("--json", action="store_true", help="print the episode summary as JSON")
    run.add_argument("--out", metavar="DIR", type=output_dir,
                     help="write episode.json (and observation.png, and the final plan's key frames) here")
    run.add_argument("--report", action="store_true", help="with --out: also write DIR/index.html, the episode page")
    run.add_argument("--execute", action="store_true",
                     help="execute the verified plan in MuJoCo physics afterwards (see `vilain-tamp execute`)")
    run.add_argument("--disturb", metavar="KIND=VALUE,...", help="with --execute: seeded disturbances (see execute --help)")
    run.add_argument("--no-adaptive", action="store_true", help="with --execute: never replan (open loop)")
    run.add_argument("--video", metavar="FILE", help="with --execute: write an MP4 or GIF from the scene camera")
    add_pose_arguments(run)
    add_model_arguments(run)
    run.set_defaults(func=run_run)

    demo = subparsers.add_parser(
        "demo", help="one offline slice-and-serve episode with corrective planning",
        description="Run the rules interpreter on a slice-and-serve problem, print each attempt's feedback "
        "and the final plan, and write the episode record and the observation image.")
    demo.add_argument("--out", default="out/demo", metavar="DIR", type=output_dir,
                      help="where to write (default out/demo)")
    demo.add_argument("--seed", type=seed, default=0, help="seed of the motion planner")
    demo.set_defaults(func=run_demo)


def _spec(args: argparse.Namespace) -> EpisodeSpec:
    """What to solve, as the API reads it from the flags (which checks them)."""
    from vilain_tamp.api import episode_spec

    robots = [r.strip() for r in args.robots.split(",") if r.strip()] if args.robots else None
    return episode_spec(task=args.task, number=args.problem, scene=args.scene, instruction=args.instruction,
                        paraphrase=args.paraphrase, robots=robots, benchmark=args.benchmark)


def _echo(instruction: str, limit: int = 200) -> str:
    """The instruction on one line, cut after `limit` characters (a model prompt gets it whole)."""
    flat = " ".join(instruction.split())
    return flat if len(flat) <= limit else f"{flat[:limit]}… ({len(instruction):,} characters)"


def _print_attempt(attempt: Attempt) -> None:
    label = "initial problem" if attempt.index == 0 else f"revision {attempt.index}"
    verdict = "verified plan found" if attempt.success else "failed"
    print(f"== attempt {attempt.index + 1} ({label}): {verdict}")
    for note in attempt.notes:
        print(f"   note: {note}")
    if attempt.feedback:
        text = "\n".join("   " + line for line in attempt.feedback.render().splitlines())
        print(text)


def summary(record: EpisodeRecord) -> dict[str, Any]:
    return {
        "success": record.success,
        "plan": record.plan,
        "tp_attempts": record.tp_attempts,
        "mp_attempts": record.mp_attempts,
        "time": record.time.to_dict(),
        "attempts": [
            {"index": a.index, "success": a.success, "plan": a.plan, "notes": a.notes,
             "feedback": a.feedback.to_dict() if a.feedback else None, "problem": a.problem_text, "time": a.time.to_dict()}
            for a in record.attempts
        ],
        "goal_reached_on_ground_truth": record.goal_reached_on_ground_truth,
        "failure_mode": record.failure_mode,
        "error": record.error,
        "stop": record.stop.to_dict() if record.stop else None,
        "protocol": record.protocol,
        "initial_problem": record.initial_problem,
        "environment": record.environment.to_dict() if record.environment is not None else None,
    }


def _episode(args: argparse.Namespace, spec: EpisodeSpec, settings: MethodSettings, out: str | None,
             verbose: bool) -> EpisodeRecord:
    """The episode, run by the API (which writes episode.json and observation.png into `out`)."""
    from vilain_tamp.api import run_episode

    record = run_episode(spec, settings=settings, max_cp=args.max_cp, seed=args.seed, motion_time_s=args.motion_time,
                         motion_queries=args.motion_queries, out=out, progress=_print_attempt if verbose else None,
                         initial_problem=getattr(args, "initial_problem", None))
    if out and verbose and not (Path(out) / "observation.png").is_file():  # the rules interpreter did without
        print("note: no observation image (offscreen rendering is not available here)")
    return record


def run_run(args: argparse.Namespace) -> int:
    if args.report and not args.out:
        raise InputError("--report needs --out DIR: the page is written beside episode.json")
    spec = _spec(args)
    shown = spec.scene_source or spec.scene.name
    settings = method_settings(args)
    if not args.json:
        print(f"{shown}: {_echo(spec.instruction)}")
    record = _episode(args, spec, settings, args.out, verbose=not args.json)
    if not args.json:
        _print_verdict(record)
    if args.out:
        from vilain_tamp.cli.report_command import executed_video, write_report, write_run_key_frames

        write_run_key_frames(args.out, record, quiet=args.json)
    code = 0 if record.success else 1
    rounds = None
    if args.execute and record.success:
        rounds = _execute_with_correction(args, spec, settings, record, shown)
        code = 0 if rounds and rounds[-1].execution.success else 1
    if args.json:
        print(json.dumps(_json_summary(args, record, rounds), indent=2))
    if args.report:
        write_report(args.out, video=executed_video(args.video) if args.execute else None, quiet=args.json)
    return code


def add_pose_arguments(parser: argparse.ArgumentParser | argparse._ArgumentGroup) -> None:
    """--poses and --box-noise (run and eval)."""
    parser.add_argument("--poses", choices=("truth", "perceived"), default="truth",
                        help="what TAMP plans on: the scene's true poses (default), or positions perceived from "
                             "the objects' boxes and the rendered depth image")
    parser.add_argument("--box-noise", type=positive(1.0), metavar="S",
                        help="with --poses perceived: shift every item's box by Gaussian noise of S (normalised "
                             "image units, seeded by --seed)")


def _budget(args: argparse.Namespace) -> TampBudget:
    """The TAMP budget of the command's flags (the planner is imported only when an episode runs)."""
    from vilain_tamp.api.budgets import tamp_budget

    return tamp_budget(motion_time_s=args.motion_time, seed=args.seed, motion_queries=args.motion_queries)


def _execute_with_correction(args: argparse.Namespace, spec: EpisodeSpec, settings: MethodSettings,
                             record: EpisodeRecord, shown: str) -> list[ExecutionRound] | None:
    """Execute the verified plan; when adaptive execution finds no motion plan from the observed
    world, plan again on that world (paper V-D: back to the corrective loop, within N_CP) and
    execute the new plan. Returns the execution rounds (None when the plan could not be realised)."""
    from vilain_tamp.cli.execute_command import print_execution
    from vilain_tamp.pipeline.execute_episode import PlanNotRealised
    from vilain_tamp.pipeline.execution_loop import execute_with_correction, rounds_document

    def show(done: ExecutionRound) -> None:
        if args.json:
            return
        print_execution(done.execution, shown)
        if done.correction is not None:
            print(f"task-level correction after step {done.correction.after_step}: {done.correction.note}")
            if done.correction.record is not None and done.correction.record.success:
                plan = done.correction.record.plan
                print("corrected plan:\n" + "\n".join(f" {i}) {s}" for i, s in enumerate(plan, 1)))

    try:
        rounds = execute_with_correction(spec, settings, record, max_cp=args.max_cp, seed=args.seed,
                                         budget=_budget(args), disturb=args.disturb, adaptive=not args.no_adaptive,
                                         video=args.video, source=shown, on_round=show)
    except PlanNotRealised as why:
        print(why, file=sys.stderr if args.json else sys.stdout)  # --json keeps stdout one JSON document
        return None
    if args.out:
        path = Path(args.out) / "execution.json"
        path.write_text(json.dumps(rounds_document(rounds), indent=2) + "\n", encoding="utf-8")
    return rounds


def _json_summary(args: argparse.Namespace, record: EpisodeRecord,
                  rounds: list[ExecutionRound] | None) -> dict[str, Any]:
    """What `run --json` prints: the episode summary, and with --execute its "execution", the
    document DIR/execution.json holds (null when nothing was executed)."""
    data = summary(record)
    if args.execute:
        from vilain_tamp.pipeline.execution_loop import rounds_document

        data["execution"] = rounds_document(rounds) if rounds is not None else None
    return data


def _print_verdict(record: EpisodeRecord) -> None:
    perceived = record.attempts[0].stats.perceived_poses if record.attempts else None
    for pose in perceived or ():  # planned on perceived poses: where each object was thought to be
        x, y, _ = pose.xyz
        print(f"perceived: {pose.name} at ({x:.3f}, {y:.3f}) on {pose.support} "
              f"({100 * pose.error_m:.1f} cm from the truth)")
    if record.error:
        print(f"episode ended early: {record.error}")
    if record.stop:
        print(f"corrective planning stopped early ({record.stop.kind}): {record.stop.message}")
    if record.plan_found:
        print("final plan:")
        for i, step in enumerate(record.plan, 1):
            print(f" {i}) {step}")
    if record.goal_reached_on_ground_truth is not None:
        print(f"goal reached on the ground truth: {'yes' if record.goal_reached_on_ground_truth else 'no'}")
    t = record.time
    print(f"success: {'yes' if record.success else 'no'}; attempts: {len(record.attempts)} "
          f"(#TP {record.tp_attempts}, #MP {record.mp_attempts}); time {t.total_s or 0.0:.2f} s "
          f"(task planning {t.task_planning_s:.2f} s, motion planning {t.motion_planning_s:.2f} s); "
          f"protocol {record.protocol}")


def run_demo(args: argparse.Namespace) -> int:
    from vilain_tamp.api import episode_spec

    spec = episode_spec(task=DEMO_TASK, number=DEMO_PROBLEM)
    print(f"vilain-tamp demo: {spec.scene_source}: \"{spec.instruction}\" (rules interpreter, offline, N_CP,max = 3)")
    motion = api.default_motion_budget()
    ns = argparse.Namespace(max_cp=3, seed=args.seed, motion_time=motion.wall_clock_s, motion_queries=motion.queries)
    record = _episode(ns, spec, MethodSettings(), args.out, verbose=True)
    _print_verdict(record)
    print(f"wrote {Path(args.out) / 'episode.json'} and {Path(args.out) / 'observation.png'}")
    return 0 if record.success else 1
