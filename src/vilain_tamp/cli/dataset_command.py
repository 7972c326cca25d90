"""`vilain-tamp dataset list|show`: the benchmark's tasks and problems."""

from __future__ import annotations

import argparse
import json

from vilain_tamp.benchmark.dataset import TASKS, list_problems, load_problem


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("dataset", help="list and show the benchmark problems",
                                   description="The five-task cooking benchmark (paper Section V).")
    sub = parser.add_subparsers(dest="dataset_command", metavar="{list,show}")
    lister = sub.add_parser("list", help="every problem, one line each")
    lister.add_argument("--task", choices=TASKS, help="only this task")
    lister.add_argument("--json", action="store_true", help="print JSON")
    lister.set_defaults(func=run_list)
    shower = sub.add_parser("show", help="one problem: files, instruction, paraphrases")
    shower.add_argument("task", choices=TASKS, metavar="TASK", help=f"one of {', '.join(TASKS)}")
    shower.add_argument("number", type=int, metavar="N", help="problem number (from 1)")
    shower.add_argument("--json", action="store_true", help="print JSON")
    shower.set_defaults(func=run_show)
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def run_list(args: argparse.Namespace) -> int:
    problems = list_problems(args.task)
    if args.json:
        print(json.dumps([p.to_dict() for p in problems], indent=2))
        return 0
    for p in problems:
        arms = f" [{', '.join(p.robots)} only]" if p.robots else ""
        label = " [infeasible as posed]" if p.infeasible else ""
        print(f"{p.task:22s} {p.number:2d}  {p.instruction}{arms}{label}")
    print(f"; {len(problems)} problems")
    return 0


def run_show(args: argparse.Namespace) -> int:
    p = load_problem(args.task, args.number)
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
    print(f"  scene: {p.scene_path}\n  ground truth: {p.problem_path}\n  boxes: {p.boxes_path}")
    return 0
