"""`vilain-tamp dataset list|show|import`: the benchmark's tasks and problems, and importing the authors' dataset."""

from __future__ import annotations

import argparse
import json

from vilain_tamp import api
from vilain_tamp.cli.arguments import add_motion_budget, count, output_dir, path_text

_BENCHMARK_HELP = "a benchmark directory in this layout (e.g. written by `dataset import`) instead of the packaged one"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("dataset", help="list, show and import benchmark problems",
                                   description="The five-task cooking benchmark (paper Section V).")
    sub = parser.add_subparsers(dest="dataset_command", metavar="{list,show,import,generate}")
    tasks = api.benchmark_tasks()
    lister = sub.add_parser("list", help="every problem, one line each")
    lister.add_argument("--task", choices=tasks, help="only this task")
    lister.add_argument("--benchmark", metavar="DIR", type=path_text, help=_BENCHMARK_HELP)
    lister.add_argument("--json", action="store_true", help="print JSON")
    lister.set_defaults(func=run_list)
    shower = sub.add_parser("show", help="one problem: files, instruction, paraphrases")
    shower.add_argument("task", choices=tasks, metavar="TASK", help=f"one of {', '.join(tasks)}")
    shower.add_argument("number", type=count(1), metavar="N", help="problem number (from 1)")
    shower.add_argument("--benchmark", metavar="DIR", type=path_text, help=_BENCHMARK_HELP)
    shower.add_argument("--json", action="store_true", help="print JSON")
    shower.set_defaults(func=run_show)
    importer = sub.add_parser(
        "import", help="read the authors' ViLaIn-TAMP dataset layout and write this benchmark's layout",
        description="Read DIR in the layout the ViLaIn-TAMP authors published (per task folder: problems/problemN.pddl "
        "or success_problems/ and failure_problems/, instructions/problemN.txt, bboxes/problemN.json and "
        "bboxes/fixed_objects.json, optionally observations/ and descriptions/), translate each problem into this "
        "project's domain, build this kitchen's scene for it (foods sized from their boxes), and write "
        "OUT/<task>/<NN>/{scene.json, problem.pddl, instruction.json, boxes.json}, the authors' photo as "
        "observation.png|jpg and their failure_problems/ file as recorded_failures/01.pddl, and OUT/import_report.json, "
        "which lists every translation made and every size estimated. Use the result "
        "with --benchmark OUT in `dataset`, `run` and `eval`. Exit 0 when at least one problem was imported, 1 when "
        "none could be, 2 on bad input.")
    importer.add_argument("source", metavar="DIR", type=path_text,
                          help="the authors' dataset folder (one folder per task)")
    importer.add_argument("--out", required=True, metavar="OUT", type=output_dir,
                          help="where to write the benchmark (must be empty)")
    importer.add_argument("--force", action="store_true",
                          help="replace a previous import in OUT (only its task folders and import_report.json)")
    importer.add_argument("--json", action="store_true", help="print the import report as JSON")
    importer.add_argument("--brief", action="store_true", help="one line per problem, without the list of changes")
    importer.set_defaults(func=run_import)
    _register_generate(sub)
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def run_list(args: argparse.Namespace) -> int:
    problems = api.list_problems(args.task, args.benchmark)
    if args.json:
        print(json.dumps([p.to_dict() for p in problems], indent=2))
        return 0
    for p in problems:
        arms = f" [{', '.join(p.robots)} only]" if p.robots else ""
        label = " [infeasible as posed]" if p.infeasible else ""
        source = f" [authors' {p.source.replace('_', ' ')}]" if p.source and p.source != "problems" else ""
        failures = f" [{len(p.recorded_failures)} recorded failure{'s' if len(p.recorded_failures) > 1 else ''}]" \
            if p.recorded_failures else ""
        print(f"{p.task:22s} {p.number:2d}  {p.instruction}{arms}{label}{source}{failures}")
    print(f"; {len(problems)} problems")
    return 0


def run_show(args: argparse.Namespace) -> int:
    p = api.load_benchmark_problem(args.task, args.number, args.benchmark)
    data = p.to_dict()
    data["scene"] = str(p.scene_path)
    data["problem"] = str(p.problem_path)
    data["number"] = p.number
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    print(f"{p.id}: {p.instruction}")
    for text in p.paraphrases:
        print(f"  also: {text}")
    if p.robots:
        print(f"  arms allowed: {', '.join(p.robots)}")
    print(f"  traps: {', '.join(p.traps) or 'none'}")
    if p.source:
        print(f"  imported from the authors' {p.source}")
    print(f"  scene: {p.scene_path}\n  ground truth: {p.problem_path}\n  boxes: {p.boxes_path}")
    if p.observation_path:
        print(f"  observation: {p.observation_path}")
    for k, failure in enumerate(p.recorded_failures, 1):
        print(f"  recorded failure {k}: {p.directory / failure.file}" + (f" (from {failure.source})" if failure.source else ""))
        print(f"    lacks: {', '.join(failure.lacks) or 'nothing'}; adds: {', '.join(failure.adds) or 'nothing'}")
    return 0


def run_import(args: argparse.Namespace) -> int:
    report = api.import_dataset(args.source, args.out, force=args.force)
    if args.json:
        print(report.dumps(), end="")
    else:
        print(report.render(details=not args.brief))
        if report.imported:
            print(f"wrote {args.out} (the report is {api.import_report_path(args.out)}); try: vilain-tamp dataset list "
                  f"--benchmark {args.out}")
        else:
            print(f"nothing could be imported; nothing was written to {args.out}")
    return 0 if report.imported else 1


MAX_GENERATED = 10_000  # problems one call generates


def _foods_range(text: str) -> tuple[int, int]:
    """MIN..MAX (or one number) of foods in a generated scene."""
    low, dots, high = text.partition("..")
    try:
        if dots and not high:
            raise ValueError(text)
        pair = (int(low), int(high or low))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected MIN..MAX such as 1..3, got {text!r}") from None
    return pair


def _register_generate(sub: argparse._SubParsersAction) -> None:
    choices = api.generation_choices()

    gen = sub.add_parser(
        "generate", help="sample new problems in the benchmark layout, each labelled by planning it",
        description=f"Sample N problems of TASK ({', '.join(choices.tasks)}) and write OUT/<task>/<NN>/{{scene.json, "
        "instruction.json, problem.pddl, boxes.json, generated.json}, with --observation also observation.png, and "
        "OUT/generate_report_TASK.json. With --traps, each problem draws none, one or two of the named traps that apply to "
        "its task. Each problem is labelled feasible, needs_correction or infeasible by planning it, in --workers "
        "processes at once; the same seed gives the same files, whatever the number of workers.")
    gen.add_argument("--task", required=True, metavar="TASK", help=", ".join(choices.tasks))
    gen.add_argument("--n", required=True, type=count(1, MAX_GENERATED), metavar="N",
                     help=f"how many problems (at most {MAX_GENERATED})")
    gen.add_argument("--seed", type=count(0), default=0, metavar="S", help="the generator's seed (default 0)")
    gen.add_argument("--foods", type=_foods_range, default=(1, 2), metavar="MIN..MAX",
                     help="foods in each scene, the goal's first (default 1..2); an occupied target or two servings "
                     "add the foods they need")
    gen.add_argument("--shapes", default=",".join(choices.shapes), metavar="LIST",
                     help=f"draw only foods of these shapes, a comma list of {', '.join(choices.shapes)} (default all)")
    gen.add_argument("--traps", default="", metavar="LIST",
                     help=f"traps a problem may draw, a comma list of {', '.join(choices.traps)}, or all (default none)")
    gen.add_argument("--distractors", type=count(0), default=0, metavar="K", help="boxes on the table (default 0)")
    add_motion_budget(gen, "each labelling motion search", choices.label_queries, choices.label_wall_clock_s, "--motion-s")
    gen.add_argument("--workers", type=count(1, 256), default=None, metavar="N",
                     help="problems labelled at once, each in its own process (default: the CPUs available)")
    gen.add_argument("--observation", action="store_true", help="also write observation.png, the camera's image")
    gen.add_argument("--out", required=True, metavar="OUT", type=output_dir, help="where to write the problems")
    gen.add_argument("--json", action="store_true", help="print the report as JSON")
    gen.set_defaults(func=run_generate)


def run_generate(args: argparse.Namespace) -> int:
    params = api.generation_params(args.task, args.n, seed=args.seed, foods=tuple(args.foods),
                                   distractors=args.distractors, motion_s=args.motion_s, shapes=args.shapes,
                                   traps=args.traps, observation=args.observation,
                                   motion_queries=args.motion_queries)
    log = None if args.json else (lambda row: print(f"{row['id']:26s} {row['label']:17s} {row['seconds']:5.1f}s  "
                                                    f"[{', '.join(row['traps']) or 'no trap'}] {row['reason']}", flush=True))
    report = api.generate_problems(params, args.out, log=log, workers=args.workers)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        for skip in report["skipped"]:
            print(f"skipped draw {skip['draw']}: {skip['note']}")
        counts = ", ".join(f"{n} {name}" for name, n in report["labels"].items())
        print(f"; {len(report['problems'])} problems written to {args.out} ({counts}); try: vilain-tamp dataset list "
              f"--benchmark {args.out}")
    return 0 if report["problems"] else 1
