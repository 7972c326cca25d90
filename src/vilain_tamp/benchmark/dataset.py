"""Reading the benchmark: tasks, problems, their files.

The packaged benchmark is the default; every reader also takes `root`, another directory in the
same layout (`<task>/<NN>/{scene.json, problem.pddl, instruction.json, boxes.json}`), such as one
written by `vilain-tamp dataset import`. Such a directory is user input: a missing or malformed
file is an `InputError` naming it, never a traceback.

Tasks: the paper's five (`TASKS`, the packaged benchmark's), and those another directory may hold
besides (`EXTRA_TASKS`: the authors' published dataset has a sixth, `reachability`). An imported
problem may also name, in its instruction.json, the authors' photo of it (`observation`, a file
of its folder) and their recorded wrong interpretations of it (`recorded_failures`, PDDL files
under its folder, each with the facts it lacks and adds against the ground truth).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Sequence

from vilain_tamp.contract.episode import EpisodeSpec, Photo
from vilain_tamp.errors import InputError
from vilain_tamp.perception.photo_camera import PhotoCamera

if TYPE_CHECKING:
    from vilain_tamp.symbolic.domain import Domain
    from vilain_tamp.symbolic.problem.value import Problem
    from vilain_tamp.world.scene.types import Scene

TASKS = ("pick_and_place", "pick_obstacle_dual", "pick_obstacle_single", "slice_food", "slice_and_serve")
#: tasks a benchmark directory may hold beyond the paper's five (the packaged benchmark has none of them)
EXTRA_TASKS = ("reachability",)
ALL_TASKS = TASKS + EXTRA_TASKS
#: what planning a problem's ground truth says of it (a generated problem stores its label in
#: instruction.json; another problem's is read from its infeasible and needs-correction fields)
LABELS = ("feasible", "needs_correction", "infeasible")


def benchmark_dir() -> Path:
    """The packaged benchmark directory (vilain_tamp/data/benchmark)."""
    return Path(str(resources.files("vilain_tamp") / "data" / "benchmark"))


def resolve_root(root: str | Path | None) -> Path:
    """The benchmark directory to read: the packaged one for None, else `root`, which must exist."""
    if root is None:
        return benchmark_dir()
    path = Path(root)
    if not path.exists():
        raise InputError(f"{path}: no such benchmark directory")
    if not path.is_dir():
        raise InputError(f"{path}: not a directory (expected a benchmark directory with one folder per task)")
    return path


def tasks_in(root: str | Path | None = None) -> list[str]:
    """The tasks that have at least one problem in a benchmark directory, in benchmark order."""
    base = resolve_root(root)
    return [task for task in ALL_TASKS if _numbered(base / task)]


def _numbered(folder: Path) -> list[Path]:
    """Problem folders of a task (names made of digits), in numeric order."""
    if not folder.is_dir():
        return []
    found = [p for p in folder.iterdir() if p.is_dir() and p.name.isascii() and p.name.isdigit()]
    return sorted(found, key=lambda p: (int(p.name), p.name))


@dataclass(frozen=True)
class RecordedFailure:
    """A wrong interpretation of a problem kept with it (the authors' failure_problems/ file)."""

    file: str  # relative to the problem's folder
    source: str  # where it came from
    lacks: tuple[str, ...]  # facts (and goal literals) of the ground truth it does not have
    adds: tuple[str, ...]  # ... and those it has that the ground truth does not

    def to_dict(self, directory: Path) -> dict:
        return {"problem": str(directory / self.file), "source": self.source, "lacks": list(self.lacks),
                "adds": list(self.adds)}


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
    #: for an imported problem, the authors' set it came from (problems, success_problems,
    #: failure_problems); "" for the packaged benchmark
    source: str = ""
    #: the label stored with the problem ("" when it has none: then `label` derives it)
    stored_label: str = ""
    #: the photo of the problem's scene kept with it (a file name in `directory`; "" for none)
    observation: str = ""
    recorded_failures: tuple[RecordedFailure, ...] = ()
    #: the photo's size in pixels, and the fixed objects' boxes on it (normalised), as imported
    observation_size: tuple[int, int] | None = None
    observation_fixed_boxes: tuple[tuple[str, tuple[float, float, float, float]], ...] = ()
    observation_camera: PhotoCamera | None = None  # the camera fitted to the photo at import

    def photo(self) -> Photo | None:
        """The photo kept with the problem, for an episode to show a model (None without one)."""
        if not self.observation:
            return None
        return Photo(str(self.observation_path), self.observation_size, self.observation_fixed_boxes,
                     self.observation_camera)

    @property
    def label(self) -> str:
        """feasible, needs_correction or infeasible (one of LABELS)."""
        if self.stored_label:
            return self.stored_label
        return "infeasible" if self.infeasible else "needs_correction" if self.needs_correction else "feasible"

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
    def observation_path(self) -> Path | None:
        """The photo of the scene kept with the problem (an imported problem's authors' photo), or None."""
        return self.directory / self.observation if self.observation else None

    @property
    def id(self) -> str:
        return f"{self.task}/{self.number:02d}"

    def scene(self) -> Scene:
        from vilain_tamp.world.scene.io import load

        return load(self.scene_path)

    def ground_truth(self, domain: Domain | None = None) -> Problem:
        from vilain_tamp.symbolic.domain import load_domain
        from vilain_tamp.symbolic.problem.parse import parse_problem

        parsed = parse_problem(self.problem_path.read_text(encoding="utf-8"), domain or load_domain())
        if parsed.problem is None:  # a broken benchmark file is our bug, not the user's input
            raise RuntimeError(f"ground truth of {self.id} does not parse: {parsed.issues[0].message}")
        return parsed.problem

    def episode_spec(self, instruction: str | None = None, *, paraphrase: int | None = None,
                     robots: Sequence[str] | None = None, domain: Domain | None = None) -> EpisodeSpec:
        """The inputs of an episode on this problem: its scene, its ground truth (to judge by), its
        arms unless `robots` names others, and its instruction, or `instruction`, or its
        `paraphrase`-th paraphrase (from 1; InputError when it has no such paraphrase)."""
        text = instruction or self.instruction
        if paraphrase is not None:
            if not 1 <= paraphrase <= len(self.paraphrases):
                raise InputError(f"problem {self.id} has paraphrases 1 to {len(self.paraphrases)}", argument="paraphrase")
            text = self.paraphrases[paraphrase - 1]
        return EpisodeSpec(text, self.scene(), self.ground_truth(domain), tuple(robots) if robots else self.robots,
                           task=self.task, problem_id=self.number, scene_source=self.id, photo=self.photo(),
                           benchmark=str(self.directory.parent.parent))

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
            "label": self.label,
            **({"infeasible": self.infeasible} if self.infeasible else {}),
            **({"needs_correction": list(self.needs_correction)} if self.needs_correction else {}),
            **({"source": self.source} if self.source else {}),
            "scene": str(self.scene_path),
            "problem_file": str(self.problem_path),
            "boxes": str(self.boxes_path),
            **({"observation": str(self.observation_path)} if self.observation else {}),
            **({"recorded_failures": [f.to_dict(self.directory) for f in self.recorded_failures]}
               if self.recorded_failures else {}),
        }


def _check_task(task: str) -> None:
    if task not in ALL_TASKS:
        raise InputError(f"no task '{task}' (tasks: {', '.join(ALL_TASKS)})")


def list_problems(task: str | None = None, root: str | Path | None = None) -> list[BenchmarkProblem]:
    """Every problem of a task (or of all tasks), from the packaged benchmark or from `root`."""
    base = resolve_root(root)
    tasks = [task] if task else list(ALL_TASKS)
    out = []
    for name in tasks:
        _check_task(name)
        for directory in _numbered(base / name):
            out.append(_read(name, directory))
    return out


def load_problem(task: str, number: int, root: str | Path | None = None) -> BenchmarkProblem:
    """Problem `number` of `task`, from the packaged benchmark or from `root`; InputError naming the problems there are."""
    _check_task(task)
    base = resolve_root(root)
    directory = base / task / f"{number:02d}"
    if not directory.is_dir():
        numbers = [int(p.name) for p in _numbered(base / task)]
        if not numbers:
            raise InputError(f"task '{task}' has no problems" + (f" in {base}" if root is not None else ""))
        if numbers == list(range(1, len(numbers) + 1)):
            raise InputError(f"task '{task}' has no problem {number} (problems 1 to {len(numbers)})")
        raise InputError(f"task '{task}' has no problem {number} (problems {', '.join(map(str, numbers))})")
    return _read(task, directory)


def _strings(value: object, path: Path, key: str) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise InputError(f"'{key}' must be a list of strings", where=str(path))
    return tuple(value)


_FILE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}$")


def _own_file(value: object, path: Path, key: str) -> str:
    """A file of the problem's folder named in instruction.json: a relative path, no '..', existing."""
    parts = value.split("/") if isinstance(value, str) else []
    if not isinstance(value, str) or not parts or len(parts) > 2 or not all(
            _FILE_NAME.match(p) and p.strip(".") for p in parts):
        raise InputError(f"'{key}' must name a file of the problem's folder (such as observation.png or "
                         f"recorded_failures/01.pddl), got {value!r}", where=str(path))
    target = path.parent / value
    if target.is_symlink() or not target.is_file():
        raise InputError(f"'{key}' names {value}, which is not a file in {path.parent}", where=str(path))
    return value


def _failures(value: object, path: Path) -> tuple[RecordedFailure, ...]:
    if not isinstance(value, list):
        raise InputError("'recorded_failures' must be a list of objects with problem, source, lacks and adds",
                         where=str(path))
    out = []
    for i, entry in enumerate(value):
        key = f"recorded_failures[{i}]"
        if not isinstance(entry, dict) or not isinstance(entry.get("source", ""), str):
            raise InputError(f"'{key}' must be an object with problem, source, lacks and adds", where=str(path))
        out.append(RecordedFailure(_own_file(entry.get("problem"), path, f"{key}.problem"), entry.get("source", ""),
                                   _strings(entry.get("lacks", []), path, f"{key}.lacks"),
                                   _strings(entry.get("adds", []), path, f"{key}.adds")))
    return tuple(out)


def _read(task: str, directory: Path) -> BenchmarkProblem:
    path = directory / "instruction.json"
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError("no such file (every problem folder needs instruction.json)", where=str(path)) from None
    except (OSError, UnicodeDecodeError) as error:
        raise InputError(f"cannot read the file: {error}", where=str(path)) from None
    except json.JSONDecodeError as error:
        raise InputError(f"not valid JSON: {error.msg} (line {error.lineno} column {error.colno})", where=str(path)) from None
    if not isinstance(meta, dict) or not isinstance(meta.get("instruction"), str) or not meta["instruction"].strip():
        raise InputError("expected a JSON object with a non-empty \"instruction\" string", where=str(path))
    robots = _strings(meta["robots"], path, "robots") if meta.get("robots") else None
    label = meta.get("label") or ""  # absent or null: derived from the other fields
    if label != "" and label not in LABELS:
        raise InputError(f"'label' must be one of {', '.join(LABELS)}, got {label!r}", where=str(path))
    if label and (label == "infeasible") != bool(meta.get("infeasible")):
        said = "says why it is infeasible" if meta.get("infeasible") else "gives no reason it is infeasible"
        raise InputError(f"'label' is {label!r} but the file {said} ('infeasible'): the two must agree",
                         where=str(path))
    return BenchmarkProblem(task, int(directory.name), directory, meta["instruction"],
                            _strings(meta.get("paraphrases", []), path, "paraphrases"), robots,
                            _strings(meta.get("traps", []), path, "traps"), str(meta.get("infeasible", "")),
                            _strings(meta.get("ground_truth_needs_correction", []), path, "ground_truth_needs_correction"),
                            str(meta.get("source", "")), label,
                            _own_file(meta["observation"], path, "observation") if meta.get("observation") else "",
                            _failures(meta.get("recorded_failures", []), path),
                            _size(meta.get("observation_size"), path), _fixed_boxes(meta.get("observation_fixed_boxes"), path),
                            _camera(meta.get("observation_camera"), path))


def _camera(value: object, path: Path) -> PhotoCamera | None:
    """`observation_camera`: the camera the import fitted to the photo (perception/photo_camera.py), read strictly, or absent."""
    if value is None:
        return None
    try:
        return PhotoCamera.from_record(value)
    except ValueError as error:
        raise InputError(f"'observation_camera' is malformed: {error}", where=str(path)) from None


def _size(value: object, path: Path) -> tuple[int, int] | None:
    """`observation_size`: [width, height] in pixels, or absent."""
    if value is None:
        return None
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) and 0 < v <= 100_000 for v in value)):
        raise InputError(f"'observation_size' must be [width, height] in pixels, got {value!r}", where=str(path))
    return value[0], value[1]


def _fixed_boxes(value: object, path: Path) -> tuple[tuple[str, tuple[float, float, float, float]], ...]:
    """`observation_fixed_boxes`: [[name, [xmin, ymin, xmax, ymax]], ...] normalised to the photo, or absent."""
    if value is None:
        return ()
    expected = "'observation_fixed_boxes' must be a list of [name, [xmin, ymin, xmax, ymax]] normalised to 0..1"
    if not isinstance(value, list):
        raise InputError(expected, where=str(path))
    out = []
    for entry in value:
        ok = (isinstance(entry, list) and len(entry) == 2 and isinstance(entry[0], str) and isinstance(entry[1], list)
              and len(entry[1]) == 4 and all(isinstance(v, (int, float)) and not isinstance(v, bool) and 0 <= v <= 1
                                             for v in entry[1]))
        if not ok:
            raise InputError(f"{expected}, got {entry!r}", where=str(path))
        xmin, ymin, xmax, ymax = (float(v) for v in entry[1])
        out.append((entry[0], (xmin, ymin, xmax, ymax)))
    return tuple(out)
