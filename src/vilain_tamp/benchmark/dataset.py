"""Reading the benchmark: tasks, problems, their files."""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from vilain_tamp.errors import InputError

TASKS = ("pick_and_place", "pick_obstacle_dual", "pick_obstacle_single", "slice_food", "slice_and_serve")


def benchmark_dir() -> Path:
    return Path(str(resources.files("vilain_tamp") / "data" / "benchmark"))


@dataclass(frozen=True)
class BenchmarkProblem:
    """One benchmark problem: where its files are and what it asks."""

    task: str
    number: int
    directory: Path
    instruction: str
    paraphrases: tuple[str, ...]
    robots: tuple[str, ...] | None
    traps: tuple[str, ...]
    #: why the problem has no verified plan as posed ("" for a feasible problem)
    infeasible: str = ""
    #: the failure kinds the ground truth itself meets first at the motion level, each needing
    #: a correction before a plan verifies (a trap: a model's problem meets them too)
    needs_correction: tuple[str, ...] = ()

    @property
    def scene_path(self) -> Path:
        return self.directory / "scene.json"

    @property
    def problem_path(self) -> Path:
        """The ground-truth PDDL problem (for judging only; interpreters never read it)."""
        return self.directory / "problem.pddl"

    @property
    def boxes_path(self) -> Path:
        return self.directory / "boxes.json"

    @property
    def id(self) -> str:
        return f"{self.task}/{self.number:02d}"

    def scene(self):
        from vilain_tamp.world.scene import load

        return load(self.scene_path)

    def ground_truth(self, domain=None):
        from vilain_tamp.symbolic.domain import load_domain
        from vilain_tamp.symbolic.problem import parse_problem

        parsed = parse_problem(self.problem_path.read_text(encoding="utf-8"), domain or load_domain())
        if parsed.problem is None:  # a broken benchmark file is our bug, not the user's input
            raise RuntimeError(f"ground truth of {self.id} does not parse: {parsed.issues[0].message}")
        return parsed.problem

    def to_dict(self) -> dict:
        return {
            "task": self.task,
            "problem": self.number,
            "id": self.id,
            "instruction": self.instruction,
            "paraphrases": list(self.paraphrases),
            "robots": list(self.robots) if self.robots else None,
            "traps": list(self.traps),
            "feasible": not self.infeasible,
            **({"infeasible": self.infeasible} if self.infeasible else {}),
            **({"needs_correction": list(self.needs_correction)} if self.needs_correction else {}),
            "scene": str(self.scene_path),
            "problem_file": str(self.problem_path),
            "boxes": str(self.boxes_path),
        }


def _check_task(task: str) -> None:
    if task not in TASKS:
        raise InputError(f"no task '{task}' (tasks: {', '.join(TASKS)})")


def list_problems(task: str | None = None) -> list[BenchmarkProblem]:
    tasks = [task] if task else list(TASKS)
    out = []
    for name in tasks:
        _check_task(name)
        root = benchmark_dir() / name
        for directory in sorted(p for p in root.iterdir() if p.is_dir()) if root.exists() else []:
            out.append(_read(name, directory))
    return out


def load_problem(task: str, number: int) -> BenchmarkProblem:
    _check_task(task)
    directory = benchmark_dir() / task / f"{number:02d}"
    if not directory.is_dir():
        count = len(list_problems(task))
        raise InputError(f"task '{task}' has no problem {number} (problems 1 to {count})")
    return _read(task, directory)


def _read(task: str, directory: Path) -> BenchmarkProblem:
    meta = json.loads((directory / "instruction.json").read_text(encoding="utf-8"))
    robots = tuple(meta["robots"]) if meta.get("robots") else None
    return BenchmarkProblem(task, int(directory.name), directory, meta["instruction"], tuple(meta.get("paraphrases", ())),
                            robots, tuple(meta.get("traps", ())), str(meta.get("infeasible", "")),
                            tuple(meta.get("ground_truth_needs_correction", ())))
