"""`vilain-tamp dataset import`: the authors' ViLaIn-TAMP dataset, written in this benchmark's layout.

For each authors' problem: translate its PDDL (import_pddl.py), build this kitchen's scene from
its objects, `At` facts and boxes (import_scene.py), and derive the ground truth from that scene
the way the packaged benchmark is built (tamp/grounding.py): objects, initial facts and the true
`CanNotReach` set of this kitchen's geometry. Where the derived facts differ from the authors'
the difference is recorded as a change. The result must pass the project's strict problem
reader (a file that still fails is skipped with the reader's line, column and message), and Fast
Downward is asked whether it has a plan (a proven "no" marks it infeasible as posed).

Output: `<task>/<NN>/{scene.json, problem.pddl, instruction.json, boxes.json}` plus
`import_report.json`. Problem numbers are the authors' N of `problemN`, unless they repeat within
a task (success_problems/problem1 and failure_problems/problem1, or two folders of one task):
then the task's problems are numbered 1..K in the order folder, set, N, and a note says so.
`instruction.json` says which set a problem came from (`source`) and its files (`imported_from`).
Nothing is written when nothing can be imported; the output must be empty unless `force`, which
replaces only what an import writes (the five task folders and the report).
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from vilain_tamp.benchmark.dataset import TASKS
from vilain_tamp.benchmark.import_layout import (
    FileRefused,
    SourceProblem,
    discover,
    read_instruction,
    read_json,
    read_text,
)
from vilain_tamp.benchmark.import_pddl import Translation, TranslationFailed, translate_problem
from vilain_tamp.benchmark.import_report import (
    REPORT_NAME,
    Change,
    ImportedProblem,
    ImportIssue,
    ImportReport,
    SkippedProblem,
)
from vilain_tamp.benchmark.import_scene import Box, SceneRefused, build_scene, read_boxes
from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.problem import Problem, parse_problem, write_problem
from vilain_tamp.world.scene import Scene, dumps

_WHY_ADDED = {
    "HandEmpty": "every arm of this kitchen starts with an empty gripper",
    "isNotFree": "something stands there, and this domain marks such a location occupied",
    "isWorkspace": "the cutting board is this kitchen's workspace",
    "ToolHolder": "the knife holder is where this kitchen keeps its tools",
}
#: predicates whose initial facts the scene decides (besides any others tamp/facts.py derives)
_SCENE_PREDICATES = ("At", "HandEmpty", "isNotFree", "isWorkspace", "ToolHolder")


@dataclass
class _Prepared:
    """An imported problem held in memory until everything has been read."""

    source: SourceProblem
    number: int
    scene: Scene
    problem_text: str
    meta: dict
    changes: list[Change]
    warnings: list[ImportIssue] = field(default_factory=list)
    planner_status: str = ""
    plan_length: int | None = None

    @property
    def directory(self) -> str:
        return f"{self.source.task}/{self.number:02d}"


def _check_paths(source: Path, out: Path, force: bool) -> None:
    if not source.exists():
        raise InputError(f"{source}: no such directory")
    if not source.is_dir():
        raise InputError(f"{source}: not a directory (expected the authors' dataset folder, one folder per task)")
    if out.exists() and not out.is_dir():
        raise InputError(f"--out: {out} is a file, not a directory")
    a, b = source.resolve(), out.resolve()
    if a == b or a in b.parents or b in a.parents:
        raise InputError(f"--out: {out} and {source} must not contain one another")
    if out.is_dir() and any(out.iterdir()) and not force:
        raise InputError(f"--out: {out} is not empty; choose another directory, or add --force to replace a "
                         "previous import there (the task folders and import_report.json only)")


def _numbers(problems: list[SourceProblem]) -> tuple[dict[SourceProblem, int], list[ImportIssue]]:
    numbers: dict[SourceProblem, int] = {}
    notes: list[ImportIssue] = []
    for task in TASKS:
        mine = sorted((p for p in problems if p.task == task), key=SourceProblem.sort_key)
        if len({p.number for p in mine}) == len(mine):
            numbers.update({p: p.number for p in mine})
            continue
        numbers.update({p: i for i, p in enumerate(mine, 1)})
        folders = sorted({f"{p.folder}/{p.problem_set}".lstrip("/") for p in mine})
        notes.append(ImportIssue(task, "renumbered", f"problem numbers repeat across {', '.join(folders)}: {task} is "
                                 f"numbered 1 to {len(mine)} in the order folder, set (problems, success_problems, "
                                 "failure_problems), N; each instruction.json names its source"))
    return numbers, notes


def _boxes(root: Path, source: SourceProblem, warnings: list[ImportIssue]) -> dict[str, Box]:
    boxes: dict[str, Box] = {}
    for rel in (source.fixed_objects, source.bboxes):  # the problem's own boxes win
        if rel is None:
            continue
        try:
            found, issues = read_boxes(read_json(root, rel), rel)
        except FileRefused as refused:
            warnings.append(ImportIssue(refused.issue.file, refused.issue.kind, refused.issue.message + "; its boxes are "
                                        "not used", refused.issue.line, refused.issue.column))
            continue
        warnings.extend(issues)
        boxes.update(found)
    return boxes


def _fact_changes(file: str, translation: Translation, ground: Problem, left_out: set[str]) -> tuple[list[Change], list[str]]:
    """Changes between the authors' facts and the scene's, and facts no scene of this kitchen can start with."""
    changes: list[Change] = []
    for name, kind in ground.objects.items():
        if name not in translation.objects:
            changes.append(Change(file, "object_added", "", f"{name} - {kind}", "always in this kitchen"))
    derived = {atom for atom in ground.init if atom.predicate != "CanNotReach"}
    governed = set(_SCENE_PREDICATES) | {atom.predicate for atom in derived}
    theirs = set(translation.init)
    refused = [str(atom) for atom in translation.init if atom.predicate not in governed]
    for atom in sorted(derived - theirs):
        why = _WHY_ADDED.get(atom.predicate, "what this kitchen's scene implies")
        if atom.predicate == "At":
            why = "this kitchen's knife starts in its holder" if atom.args[0] == "knife" else "where the scene puts it"
        changes.append(Change(file, "fact_added", "", str(atom), why))
    for atom in sorted(a for a in theirs - derived if a.predicate in governed):
        gone = sorted(set(atom.args) & left_out)
        why = (f"mentions {', '.join(gone)}, which the problem may not use" if gone
               else "the scene built for the problem does not show it")
        changes.append(Change(file, "fact_removed", str(atom), "", why))
    for atom in sorted(a for a in ground.init if a.predicate == "CanNotReach"):
        changes.append(Change(file, "cannot_reach", "", str(atom), "this kitchen's reachability (no grasp with a "
                              "collision-free IK solution)"))
    return changes, refused


def _prepare(root: Path, source: SourceProblem, number: int, domain: Domain) -> _Prepared | SkippedProblem:
    from vilain_tamp.symbolic.planner import plan
    from vilain_tamp.tamp.grounding import ground_truth_problem

    file = source.pddl
    try:
        translation = translate_problem(read_text(root, file), file, domain)
    except FileRefused as refused:
        return SkippedProblem(file, source.task, (refused.issue,))
    except TranslationFailed as failed:
        return SkippedProblem(file, source.task, tuple(failed.issues), tuple(failed.changes))
    changes = list(translation.changes)
    warnings: list[ImportIssue] = []
    name = f"{source.task}_{number:02d}"
    if translation.name != name:
        changes.append(Change(file, "problem_name", translation.name or "(none)", name, "named after its task and number"))

    def skip(*issues: ImportIssue, translated: str = "") -> SkippedProblem:
        return SkippedProblem(file, source.task, tuple(issues), tuple(changes), translated)

    if source.instruction is None:
        return skip(ImportIssue(file, "no_instruction", f"no instructions/problem{source.number}.txt beside it"))
    try:
        instruction, several = read_instruction(root, source.instruction)
    except FileRefused as refused:
        return skip(refused.issue)
    if several:
        warnings.append(ImportIssue(source.instruction, "several_lines", "the instruction spans several lines; joined"))
    description = ""
    if source.description:
        try:
            description = " ".join(read_text(root, source.description).split())
        except FileRefused as refused:
            warnings.append(refused.issue)
    try:
        scene, placements = build_scene(translation, _boxes(root, source, warnings), name)
    except SceneRefused as refused:
        return skip(*refused.issues)
    changes += placements
    unknown = [r for r in translation.robots if r not in scene.robot_names]
    if unknown or not translation.robots:
        why = (f"this kitchen's arms are {', '.join(scene.robot_names)}, not {', '.join(unknown)}" if unknown
               else "the problem names no robot that may act")
        return skip(ImportIssue(file, "unknown_robot", why))
    robots = tuple(r for r in scene.robot_names if r in translation.robots)
    allowed = robots if len(robots) < len(scene.robot_names) else None
    ground = ground_truth_problem(scene, translation.goal, name=name, robots=allowed)
    left_out = set(scene.robot_names) - set(robots)
    fact_changes, refused_facts = _fact_changes(file, translation, ground, left_out)
    changes += fact_changes
    if refused_facts:
        return skip(ImportIssue(file, "unsupported_state", f"{', '.join(refused_facts)}: this kitchen's scenes start with "
                                "whole foods and empty grippers, so such an initial state cannot be built"))
    text = write_problem(ground)
    parsed = parse_problem(text, domain)
    if not parsed.ok:
        return skip(*(ImportIssue(file, i.kind, i.message + (f" (did you mean '{i.suggestion}'?)" if i.suggestion else ""),
                                  i.line, i.column, "translated") for i in parsed.issues), translated=text)
    result = plan(domain, text)
    meta: dict = {"task": source.task, "problem": number, "instruction": instruction, "paraphrases": [],
                  "robots": list(allowed) if allowed else None, "traps": [], "feasible": result.status != "unsolvable"}
    if result.status == "unsolvable":
        meta["infeasible"] = "Fast Downward proves that the imported ground truth has no plan"
    elif not result.solved:
        warnings.append(ImportIssue(file, "planner", f"Fast Downward did not solve the translated problem: {result.status} "
                                    f"({result.exit_meaning})"))
    if description:
        meta["description"] = description
    meta["source"] = source.problem_set
    meta["imported_from"] = {key: value for key, value in (
        ("problem", source.pddl), ("instruction", source.instruction), ("bboxes", source.bboxes),
        ("fixed_objects", source.fixed_objects), ("observation", source.observation),
        ("description", source.description)) if value}
    return _Prepared(source, number, scene, text, meta, changes, warnings, result.status,
                     len(result.steps) if result.solved else None)


def _write(out: Path, prepared: list[_Prepared], render: bool) -> None:
    unavailable: str | None = None if render else "not rendered (render=False)"
    for item in prepared:
        directory = out / item.directory
        directory.mkdir(parents=True, exist_ok=True)
        (directory / "scene.json").write_text(dumps(item.scene), encoding="utf-8")
        (directory / "problem.pddl").write_text(item.problem_text, encoding="utf-8")
        (directory / "instruction.json").write_text(json.dumps(item.meta, indent=2, ensure_ascii=False) + "\n",
                                                    encoding="utf-8")
        if unavailable is None:
            unavailable = _render_boxes(item.scene, directory / "boxes.json")
        if unavailable is not None:
            item.warnings.append(ImportIssue(item.source.pddl, "no_boxes", f"boxes.json not written: {unavailable}"))


def _render_boxes(scene: Scene, path: Path) -> str | None:
    """Render the scene with the project's camera and save its boxes; the reason when it cannot."""
    from vilain_tamp.world.camera import RenderingUnavailable, render as render_scene, save_boxes
    from vilain_tamp.world.model import build_model
    from vilain_tamp.world.state import initial_state

    try:
        model = build_model(scene)
        observation = render_scene(model, initial_state(model, scene))
    except RenderingUnavailable as error:
        return str(error)
    save_boxes(observation.boxes, path)
    return None


def _clear(out: Path) -> None:
    """Remove what an earlier import wrote (and nothing else)."""
    for task in TASKS:
        if (out / task).is_dir() and not (out / task).is_symlink():
            shutil.rmtree(out / task)
    if (out / REPORT_NAME).is_file():
        (out / REPORT_NAME).unlink()


def import_dataset(source: str | Path, out: str | Path, *, force: bool = False, render: bool = True,
                   domain: Domain | None = None) -> ImportReport:
    """Import the authors' dataset at `source` into `out`; the report says what happened to every file.

    Raises InputError for unusable paths (a missing source, a non-empty output without `force`).
    """
    source, out = Path(source), Path(out)
    _check_paths(source, out, force)
    domain = domain or load_domain()
    layout = discover(source)
    numbers, notes = _numbers(layout.problems)
    report = ImportReport(notes=layout.notes + notes)
    prepared: list[_Prepared] = []
    for problem in layout.problems:
        outcome = _prepare(source, problem, numbers[problem], domain)
        if isinstance(outcome, SkippedProblem):
            report.skipped.append(outcome)
        else:
            prepared.append(outcome)
    if not prepared:
        return report
    try:
        if force and out.is_dir():
            _clear(out)
        out.mkdir(parents=True, exist_ok=True)
        _write(out, prepared, render)
        report.imported = [ImportedProblem(p.directory, p.source.pddl, p.source.problem_set, tuple(p.changes),
                                           tuple(p.warnings), p.planner_status, p.plan_length) for p in prepared]
        (out / REPORT_NAME).write_text(report.dumps(), encoding="utf-8")
    except OSError as error:  # a full disk, a read-only directory
        raise InputError(f"cannot write {error.filename or out}: {error.strerror or error}") from None
    return report
