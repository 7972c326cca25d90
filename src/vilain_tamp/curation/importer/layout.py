"""The layout the ViLaIn-TAMP authors published their dataset in, read strictly.

One folder per task (`moving`, `object_collision-dual`, `slicing`, `reachability`, ... or this
project's own task names in any reasonable spelling), each holding `problems/problemN.pddl` (or
`success_problems/` and `failure_problems/`), `instructions/problemN.txt`, `bboxes/problemN.json`
with `bboxes/fixed_objects.json`, and optionally `observations/problemN.png|jpg` and
`descriptions/problemN.txt`. The directory is untrusted: symbolic links are not followed, files
are size-capped, text must be UTF-8 and JSON must be JSON; every refusal names the file.

A `failure_problems/problemN.pddl` is the authors' wrong interpretation of problem N of its
folder (failures.py): it is attached to that problem, not read as one; one without a
problem N beside it is reported. `mtc_ablation_slicing_only` (the authors' ablation of the
motion-level feedback: Slice Food problems without the `CanNotReach` facts) is a second set of
slice_food, numbered after the first. A folder whose name matches no task is reported and
skipped.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vilain_tamp.benchmark.dataset import ALL_TASKS
from vilain_tamp.curation.importer.report import ImportIssue

PROBLEM_SETS = ("problems", "success_problems", "failure_problems")
FAILURES = "failure_problems"
SIDE_FOLDERS = ("instructions", "bboxes", "observations", "descriptions")
MAX_FILE_BYTES = 1 << 20  # a problem, instruction or box file is a few KiB
_PROBLEM_FILE = re.compile(r"^problem([0-9]{1,4})\.pddl$")
_IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg")

#: folder names (lower case, letters and digits only) -> this project's task
TASK_ALIASES = {
    "pickandplace": "pick_and_place", "pickplace": "pick_and_place", "moving": "pick_and_place",
    "pickobstacledual": "pick_obstacle_dual", "pickobstacledualarm": "pick_obstacle_dual",
    "objectcollision": "pick_obstacle_dual", "objectcollisiondual": "pick_obstacle_dual",
    "objectcollisiondualarm": "pick_obstacle_dual",
    "pickobstaclesingle": "pick_obstacle_single", "pickobstaclesinglearm": "pick_obstacle_single",
    "objectcollisionsingle": "pick_obstacle_single", "objectcollisionsinglearm": "pick_obstacle_single",
    "slicefood": "slice_food", "slicingonly": "slice_food", "slicingfood": "slice_food",
    "sliceandserve": "slice_and_serve", "sliceserve": "slice_and_serve", "slicing": "slice_and_serve",
    "slicingandserving": "slice_and_serve", "slicingserving": "slice_and_serve",
    "reachability": "reachability",
    "mtcablationslicingonly": "slice_food",
}
#: folders holding a variant of another folder's problems: numbered after it
VARIANT_FOLDERS = {"mtcablationslicingonly"}
assert set(TASK_ALIASES.values()) == set(ALL_TASKS)


class FileRefused(Exception):
    """A file of the dataset that cannot be used; `issue` says which and why."""

    def __init__(self, issue: ImportIssue) -> None:
        super().__init__(issue.render())
        self.issue = issue


def _key(name: str) -> str:
    return re.sub(r"[^a-z0-9]", "", name.lower())


def task_for_folder(name: str) -> str | None:
    """This project's task for an authors' folder name (`PickAndPlace`, `pick-and-place`, `moving`)."""
    return TASK_ALIASES.get(_key(name))


@dataclass(frozen=True)
class SourceProblem:
    """One problem of the authors' layout: its files, relative to the imported directory (posix)."""

    task: str
    folder: str  # the authors' task folder ("" when the imported directory is itself one)
    problem_set: str
    number: int
    pddl: str
    instruction: str | None = None
    bboxes: str | None = None
    fixed_objects: str | None = None
    observation: str | None = None
    description: str | None = None
    failures: tuple[str, ...] = ()  # failure_problems/problemN.pddl of the same folder: recorded wrong interpretations

    def sort_key(self) -> tuple:
        return (ALL_TASKS.index(self.task), _key(self.folder) in VARIANT_FOLDERS, self.folder,
                PROBLEM_SETS.index(self.problem_set), self.number)


@dataclass
class Layout:
    """The problems found and the notes on everything else (ignored files, unknown folders)."""

    root: Path
    problems: list[SourceProblem] = field(default_factory=list)
    notes: list[ImportIssue] = field(default_factory=list)
    #: failure files with no problem of their number beside them: (task, file)
    unpaired: list[tuple[str, str]] = field(default_factory=list)


def _rel(root: Path, path: Path) -> str:
    return path.relative_to(root).as_posix()


def _entries(folder: Path) -> list[Path]:
    return sorted(folder.iterdir(), key=lambda p: p.name)


def _side_file(root: Path, folder: Path, side: str, name: str) -> str | None:
    path = folder / side / name
    return _rel(root, path) if path.is_file() and not path.is_symlink() else None


def discover(root: Path) -> Layout:
    """Find every task folder and problem file under `root` (or `root` as a single task folder)."""
    layout = Layout(root)
    if any((root / s).is_dir() for s in PROBLEM_SETS):
        task = task_for_folder(root.name)
        if task is None:
            layout.notes.append(ImportIssue(".", "unrecognised_task", _unknown_task(root.name)))
        else:
            _task_folder(layout, root, task)
        return layout
    for entry in _entries(root):
        rel = _rel(root, entry)
        if entry.is_symlink():
            layout.notes.append(ImportIssue(rel, "ignored", "a symbolic link; not followed"))
        elif entry.is_file():
            why = ("the authors' domain; problems are translated into this project's domain instead"
                   if entry.suffix == ".pddl" else "not a task folder")
            layout.notes.append(ImportIssue(rel, "ignored", why))
        elif entry.is_dir():
            task = task_for_folder(entry.name)
            if task is None:
                layout.notes.append(ImportIssue(rel, "unrecognised_task", _unknown_task(entry.name)))
            else:
                _task_folder(layout, entry, task)
    if not layout.problems and not any(n.kind == "unrecognised_task" for n in layout.notes):
        layout.notes.append(ImportIssue(".", "no_problems", "no task folder with problems/, success_problems/ or "
                                        "failure_problems/ holding problemN.pddl files"))
    return layout


def _unknown_task(name: str) -> str:
    return (f"folder '{name}' matches none of this project's tasks ({', '.join(ALL_TASKS)}; also moving, "
            "object_collision[-dual|-single], slicing_only, mtc_ablation_slicing_only, slicing); skipped")


def _task_folder(layout: Layout, folder: Path, task: str) -> None:
    root = layout.root
    sets = []
    for entry in _entries(folder):
        rel = _rel(root, entry)
        if entry.is_symlink():
            layout.notes.append(ImportIssue(rel, "ignored", "a symbolic link; not followed"))
        elif entry.is_dir() and entry.name in PROBLEM_SETS:
            sets.append(entry)
        elif not (entry.is_dir() and entry.name in SIDE_FOLDERS):
            layout.notes.append(ImportIssue(rel, "ignored", f"not part of the layout (expected {', '.join(PROBLEM_SETS + SIDE_FOLDERS)})"))
    if not sets:
        layout.notes.append(ImportIssue(_rel(root, folder) if folder != root else ".", "no_problems",
                                        f"no {', '.join(PROBLEM_SETS)} folder"))
    fixed = _side_file(root, folder, "bboxes", "fixed_objects.json")
    name = folder.name if folder != root else ""
    found: dict[str, dict[int, str]] = {}
    for problem_set in sets:
        for entry in _entries(problem_set):
            rel = _rel(root, entry)
            match = _PROBLEM_FILE.match(entry.name)
            if entry.is_symlink() or not entry.is_file() or not match:
                layout.notes.append(ImportIssue(rel, "ignored", "expected problemN.pddl files only"))
                continue
            n = int(match.group(1))
            if n in found.setdefault(problem_set.name, {}):
                layout.notes.append(ImportIssue(rel, "ignored", f"a second problem {n} in {problem_set.name}/ "
                                                f"(beside {found[problem_set.name][n]})"))
                continue
            found[problem_set.name][n] = rel
    failures = found.pop(FAILURES, {})
    paired: set[int] = set()
    for problem_set, files in found.items():
        for n, rel in sorted(files.items()):
            stem = Path(rel).stem
            observation = next((o for o in (_side_file(root, folder, "observations", stem + s) for s in _IMAGE_SUFFIXES) if o), None)
            # a failure file is the wrong interpretation of the success problem of its number (else of problems/)
            mine = n in failures and (problem_set == "success_problems" or n not in found.get("success_problems", {}))
            paired |= {n} if mine else set()
            layout.problems.append(SourceProblem(
                task, name, problem_set, n, rel,
                instruction=_side_file(root, folder, "instructions", f"{stem}.txt"),
                bboxes=_side_file(root, folder, "bboxes", f"{stem}.json"), fixed_objects=fixed,
                observation=observation, description=_side_file(root, folder, "descriptions", f"{stem}.txt"),
                failures=(failures[n],) if mine else ()))
    layout.unpaired += [(task, rel) for n, rel in sorted(failures.items()) if n not in paired]
    layout.problems.sort(key=SourceProblem.sort_key)


def read_text(root: Path, rel: str) -> str:
    """A UTF-8 text file of the dataset; FileRefused says what is wrong with it."""
    path = root / rel
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise FileRefused(ImportIssue(rel, "too_large", f"{size} bytes; files of this layout are a few KiB "
                                          f"(at most {MAX_FILE_BYTES} bytes accepted)"))
        data = path.read_bytes()
    except OSError as error:
        raise FileRefused(ImportIssue(rel, "unreadable", f"cannot read the file: {error.strerror or error}")) from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise FileRefused(ImportIssue(rel, "not_utf8", f"not UTF-8 text (byte 0x{data[error.start]:02x} at offset "
                                      f"{error.start})")) from None
    if "\x00" in text:
        raise FileRefused(ImportIssue(rel, "not_text", "contains NUL bytes; expected a text file"))
    return text


def _no_constants(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def read_json(root: Path, rel: str) -> Any:
    """A JSON file of the dataset (NaN and Infinity refused); FileRefused says what is wrong."""
    text = read_text(root, rel)
    try:
        return json.loads(text, parse_constant=_no_constants)
    except json.JSONDecodeError as error:
        raise FileRefused(ImportIssue(rel, "bad_json", f"not valid JSON: {error.msg}", error.lineno, error.colno)) from None
    except ValueError as error:
        raise FileRefused(ImportIssue(rel, "bad_json", f"not valid JSON: {error}")) from None
    except RecursionError:
        raise FileRefused(ImportIssue(rel, "bad_json", "JSON nested too deeply")) from None


def read_instruction(root: Path, rel: str) -> tuple[str, bool]:
    """The one instruction of a problem, whitespace collapsed; True when it spanned several lines."""
    text = read_text(root, rel)
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    if not lines:
        raise FileRefused(ImportIssue(rel, "empty_instruction", "the file holds no instruction"))
    joined = " ".join(" ".join(lines).split())
    if len(joined) > 2000:
        raise FileRefused(ImportIssue(rel, "too_large", f"an instruction of {len(joined)} characters; expected one sentence"))
    return joined, len(lines) > 1
