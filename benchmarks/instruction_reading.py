"""Reading one instruction against issue 28's target: median milliseconds per instruction.

The instructions are the phrasing corpus over every benchmark scene (vilain_tamp.interpreter.
phrasing: several families per task, with politeness, order words, coreference, sides in the
image) plus the benchmark's own instructions and paraphrases, each read by `parse_goal` with what
the rules interpreter gives it (objects, where items stand, image places, workspaces). Timed
from the instruction text to the goal, in one warm process; the lexicon of a scene is built once
and kept, as in a sweep or a session (also printed: the median when it is built for every
instruction). Also printed: how many read to their expected goal.

Run: .venv/bin/python benchmarks/instruction_reading.py [--repeat N]
"""

from __future__ import annotations

import argparse
import statistics
import time

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.environment_probe import current_environment
from vilain_tamp.interpreter.rules import lexicon
from vilain_tamp.interpreter.rules.goal import InstructionError, parse_goal
from vilain_tamp.interpreter.rules.phrasing import Setting, Task, phrasings
from vilain_tamp.symbolic import load_knowledge

TARGET_MS = 5.0


def _cases(knowledge) -> list[tuple[str, Setting, tuple[str, ...]]]:
    cases = []
    for problem in list_problems():
        setting = Setting.of_scene(problem.scene(), knowledge, problem.robots)
        truth = tuple(sorted(str(literal) for literal in problem.ground_truth().goal))
        cases += [(text, setting, truth) for text in (problem.instruction, *problem.paraphrases)]
        task = Task.of_goal(truth)
        cases += [(phrasing.text, setting, phrasing.goal) for phrasing in phrasings(task, setting)]
    return cases


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="passes over the instructions (median over all)")
    args = parser.parse_args(argv)
    print(f"environment: {current_environment().describe()}")
    knowledge = load_knowledge()
    cases = _cases(knowledge)
    times: list[float] = []
    right = 0
    for round_ in range(max(1, args.repeat)):
        for text, setting, goal in cases:
            began = time.perf_counter()
            try:
                parsed = parse_goal(text, knowledge=knowledge, **setting.reading_inputs())
            except InstructionError:
                parsed = None
            times.append(time.perf_counter() - began)
            if round_ == 0 and parsed is not None and tuple(sorted(map(str, parsed.literals))) == goal:
                right += 1
    cold: list[float] = []
    for text, setting, _ in cases:  # every reading builds its scene's lexicon afresh
        lexicon._CACHE.clear()
        began = time.perf_counter()
        try:
            parse_goal(text, knowledge=knowledge, **setting.reading_inputs())
        except InstructionError:
            pass
        cold.append(time.perf_counter() - began)
    median = statistics.median(times) * 1000
    slowest = max(times) * 1000
    print(f"instructions: {len(cases)} ({right} read to their expected goal), {max(1, args.repeat)} passes")
    print(f"reading one instruction: median {median:.2f} ms (target <= {TARGET_MS:.0f} ms), "
          f"90th percentile {sorted(times)[int(0.9 * len(times))] * 1000:.2f} ms, slowest {slowest:.2f} ms")
    print(f"with the scene's lexicon built for each instruction: median {statistics.median(cold) * 1000:.2f} ms")
    print("target met" if median <= TARGET_MS else "TARGET MISSED")
    return 0 if median <= TARGET_MS else 1


if __name__ == "__main__":
    raise SystemExit(main())
