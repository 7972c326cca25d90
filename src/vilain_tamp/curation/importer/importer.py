"""`vilain-tamp dataset import`: the authors' ViLaIn-TAMP dataset, written in this benchmark's layout.

For each authors' problem: translate its PDDL (pddl.py), build this kitchen's scene from
its objects, `At` facts and boxes (scene.py), and derive the ground truth from that scene
the way the packaged benchmark is built (tamp/reachability.py): objects, initial facts and the true
`CanNotReach` set of this kitchen's geometry. Where the derived facts differ from the authors'
the difference is recorded as a change. The result must pass the project's strict problem
reader (a file that still fails is skipped with the reader's line, column and message), and Fast
Downward is asked whether it has a plan (a proven "no" marks it infeasible as posed).

Foods are sized from their boxes (sizes.py: a camera fitted to the fixed objects' boxes in
the authors' photo); the authors' photo is kept as `observation.png|jpg` (photo.py) and a
`failure_problems/problemN.pddl` is attached to problem N as a recorded wrong interpretation
(failures.py), not imported as a problem.

Output: `<task>/<NN>/{scene.json, problem.pddl, instruction.json, boxes.json}`, with
`observation.png|jpg` and `recorded_failures/NN.pddl` when the authors have them, plus
`import_report.json`. Problem numbers are the authors' N of `problemN`, unless they repeat within
a task (two folders of one task, such as slicing_only and mtc_ablation_slicing_only): then the
first folder keeps its numbers and each later one is numbered on after the highest so far, and a
note says so. `instruction.json` says which set a problem came from (`source`) and its files
(`imported_from`). Nothing is written when nothing can be imported; the output must be empty
unless `force`, which replaces only what an import writes (the task folders and the report).
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from vilain_tamp.benchmark.catalogue import FIXED_LOCATIONS, LOCATION_SIZES, location_kind
from vilain_tamp.benchmark.dataset import ALL_TASKS
from vilain_tamp.curation.importer.failures import attach_failures
from vilain_tamp.curation.importer.layout import (
    FileRefused,
    SourceProblem,
    discover,
    read_instruction,
    read_json,
    read_text,
)
from vilain_tamp.curation.importer.pddl import Translation, TranslationFailed, translate_problem
from vilain_tamp.curation.importer.photo import copy_photo, photo_name, usable_photo_size
from vilain_tamp.curation.importer.report import (
    REPORT_NAME,
    Change,
    FailureAttachment,
    ImportedProblem,
    ImportIssue,
    ImportReport,
    SkippedProblem,
)
from vilain_tamp.curation.importer.scene import (
    Box,
    SceneRefused,
    build_scene,
    catalogue_food,
    food_locations,
    read_boxes,
)
from vilain_tamp.curation.importer.sizes import UNKNOWN_HEIGHT, CameraFit, SizeEstimate, estimate_food, fit_camera
from vilain_tamp.errors import InputError
from vilain_tamp.perception.photo_camera import PhotoCamera
from vilain_tamp.symbolic.domain import Domain, load_domain
from vilain_tamp.symbolic.problem.parse import parse_problem
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.symbolic.problem.writer import write_problem
from vilain_tamp.world.scene.io import dumps
from vilain_tamp.world.scene.types import Scene

_WHY_ADDED = {
    "HandEmpty": "every arm of this kitchen starts with an empty gripper",
    "isNotFree": "something stands there, and this domain marks such a location occupied",
    "isWorkspace": "the cutting board is this kitchen's workspace",
    "ToolHolder": "the knife holder is where this kitchen keeps its tools",
}
_FIXED = {loc["name"] for loc in FIXED_LOCATIONS}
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
    photo: str | None = None  # the authors' photo to keep
    failures: list[FailureAttachment] = field(default_factory=list)
    camera: CameraFit | None = None
    sizes: list[SizeEstimate] = field(default_factory=list)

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
    for task in ALL_TASKS:
        mine = sorted((p for p in problems if p.task == task), key=SourceProblem.sort_key)
        if len({p.number for p in mine}) == len(mine):
            numbers.update({p: p.number for p in mine})
            continue
        groups: dict[str, list[SourceProblem]] = {}
        for p in mine:
            groups.setdefault(f"{p.folder}/{p.problem_set}".lstrip("/"), []).append(p)
        (first, kept), *later = groups.items()
        task_numbers = {p: p.number for p in kept}
        said = []
        for folder, group in later:
            start = max(task_numbers.values()) + 1
            task_numbers.update({p: start + i for i, p in enumerate(group)})
            said.append(f"{folder} {start}" + (f" to {start + len(group) - 1}" if len(group) > 1 else ""))
        numbers.update(task_numbers)
        notes.append(ImportIssue(task, "renumbered", f"problem numbers repeat across {', '.join(groups)}: {first} keeps "
                                 f"its numbers, then {', '.join(said)} (in the order of N); each instruction.json names "
                                 "its source"))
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


#: the photo's size assumed when the authors give none: this kitchen's camera's, 16:9 like theirs
ASSUMED_PHOTO = (1280, 720)


def _sizes(source: SourceProblem, translation: Translation, boxes: dict[str, Box], photo: tuple[int, int] | None,
           warnings: list[ImportIssue], cameras: dict) -> tuple[CameraFit | None, list[SizeEstimate]]:
    """The camera of the authors' photo and each food's size from its box (sizes.py)."""
    where = {item: loc for item, loc in food_locations(translation).items() if item in boxes}
    if not where:
        return None, []
    if photo is None:
        warnings.append(ImportIssue(source.pddl, "no_photo", f"no photo beside it: its boxes are read as from a "
                                    f"{ASSUMED_PHOTO[0]} x {ASSUMED_PHOTO[1]} photo (16:9, as this kitchen's camera)"))
        photo = ASSUMED_PHOTO
    key = (photo, tuple(sorted((n, (b.xmin, b.ymin, b.xmax, b.ymax)) for n, b in boxes.items() if n not in where)))
    if key not in cameras:
        cameras[key] = fit_camera({n: b for n, b in boxes.items() if n not in where}, photo)
    fit = cameras[key]
    if fit is None:
        warnings.append(ImportIssue(source.bboxes or source.pddl, "no_reference", "no box of a fixed object (tray, "
                                    "cutting_board, knife_holder): the foods keep the catalogue's sizes"))
        return None, []
    estimates = [estimate_food(fit, item, catalogue_food(item) or item, loc, boxes[item]) for item, loc in where.items()]
    warnings.extend(ImportIssue(source.bboxes or source.pddl, "size", f"{e.food}: {e.note}") for e in estimates
                    if not e.applied)
    return fit, estimates


def _seen(camera: CameraFit | None, sizes: list[SizeEstimate], translation: Translation) -> dict[str, tuple[float, float, float]]:
    """Where each food stands relative to its location's centre, and its yaw, as the fitted camera sees it."""
    if camera is None:
        return {}
    where = food_locations(translation)
    out = {}
    for estimate in sizes:
        location = where[estimate.food]
        diameter = LOCATION_SIZES[location_kind(location)][0] if location not in _FIXED else None
        offset = camera.offset(estimate, location, diameter)
        if offset is not None:
            out[estimate.food] = (offset[0], offset[1], estimate.yaw)
    return out


def _kept_camera(fit: CameraFit) -> dict:
    """The camera fitted to the photo as the problem keeps it (perception/photo_camera.py), with the
    places of the locations whose height the fit knows (not the cutting board's: UNKNOWN_HEIGHT)."""
    geometry = fit.camera()
    places: dict[str, tuple[float, ...]] = {name: xy for name, xy in fit.places.items() if name not in UNKNOWN_HEIGHT}
    rotation = tuple(tuple(float(v) for v in row) for row in geometry.rotation)
    return PhotoCamera(fit.photo, tuple(float(v) for v in geometry.position), rotation, geometry.focal,
                       places, dict(fit.diameters)).to_record()


def _prepare(root: Path, source: SourceProblem, number: int, domain: Domain,
             cameras: dict | None = None) -> _Prepared | SkippedProblem:
    from vilain_tamp.symbolic.planner import plan
    from vilain_tamp.tamp.reachability import ground_truth_problem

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
    boxes = _boxes(root, source, warnings)
    photo = usable_photo_size(root, source.observation, warnings)
    camera, sizes = _sizes(source, translation, boxes, photo, warnings, {} if cameras is None else cameras)
    seen = _seen(camera, sizes, translation)
    try:
        scene, placements = build_scene(translation, boxes, name, {e.food: e.factor for e in sizes if e.applied}, seen)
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
    if photo is not None and source.observation:
        meta["observation"] = photo_name(source.observation)
        meta["observation_size"] = list(photo)
        # the fixed objects' boxes on the photo, as the authors give them: shown to a model in their
        # prompting style (the movable objects' boxes are the answer and never kept)
        meta["observation_fixed_boxes"] = [[name, [round(v, 5) for v in (b.xmin, b.ymin, b.xmax, b.ymax)]]
                                           for name, b in boxes.items() if name in _FIXED]
        if camera is not None:  # the camera fitted to the photo: where a model's boxes on it stand here
            meta["observation_camera"] = _kept_camera(camera)
    failures = attach_failures(root, source.failures, translation, name, domain, warnings)
    if failures:
        meta["recorded_failures"] = [f.meta() for f in failures]
    return _Prepared(source, number, scene, text, meta, changes, warnings, result.status,
                     len(result.steps) if result.solved else None, source.observation if photo else None, failures,
                     camera, sizes)


def _write(root: Path, out: Path, prepared: list[_Prepared], render: bool) -> None:
    unavailable: str | None = None if render else "not rendered (render=False)"
    for item in prepared:
        directory = out / item.directory
        directory.mkdir(parents=True, exist_ok=True)
        (directory / "scene.json").write_text(dumps(item.scene), encoding="utf-8")
        (directory / "problem.pddl").write_text(item.problem_text, encoding="utf-8")
        (directory / "instruction.json").write_text(json.dumps(item.meta, indent=2, ensure_ascii=False) + "\n",
                                                    encoding="utf-8")
        if item.photo:
            copy_photo(root, item.photo, directory)
        for failure in item.failures:
            (directory / failure.file).parent.mkdir(exist_ok=True)
            (directory / failure.file).write_text(failure.text, encoding="utf-8")
        if unavailable is None:
            unavailable = _render_boxes(item.scene, directory / "boxes.json")
        if unavailable is not None:
            item.warnings.append(ImportIssue(item.source.pddl, "no_boxes", f"boxes.json not written: {unavailable}"))


def _render_boxes(scene: Scene, path: Path) -> str | None:
    """Render the scene with the project's camera and save its boxes; the reason when it cannot."""
    from vilain_tamp.world.camera import RenderingUnavailable, render as render_scene, save_boxes
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.state import initial_state

    try:
        model = build_model(scene)
        observation = render_scene(model, initial_state(model, scene))
    except RenderingUnavailable as error:
        return str(error)
    save_boxes(observation.boxes, path)
    return None


def _same_problems(prepared: list[_Prepared]) -> list[ImportIssue]:
    """A note for each imported problem that poses the same problem as an earlier one of its task:
    the same instruction, ground truth and scene (but for their names)."""
    seen: dict[tuple, str] = {}
    notes = []
    for item in prepared:
        scene = {k: v for k, v in json.loads(dumps(item.scene)).items() if k not in ("name", "description")}
        truth = item.problem_text.replace(f"{item.source.task}_{item.number:02d}", "")
        key = (item.source.task, item.meta["instruction"], truth, json.dumps(scene, sort_keys=True))
        if key in seen:
            notes.append(ImportIssue(item.directory, "same_problem", f"{item.source.pddl} poses in this kitchen the same "
                                     f"problem as {seen[key]} (instruction, scene and ground truth)"))
        else:
            seen[key] = item.directory
    return notes


def _clear(out: Path) -> None:
    """Remove what an earlier import wrote (and nothing else)."""
    for task in ALL_TASKS:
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
    report.skipped += [SkippedProblem(rel, task, (ImportIssue(rel, "no_ground_truth", "a recorded wrong interpretation "
                                                              "needs the problem it belongs to: no problems/ or "
                                                              "success_problems/ file of its number beside it"),))
                       for task, rel in layout.unpaired]
    prepared: list[_Prepared] = []
    cameras: dict = {}
    for problem in layout.problems:
        outcome = _prepare(source, problem, numbers[problem], domain, cameras)
        if isinstance(outcome, SkippedProblem):
            report.skipped.append(outcome)
        else:
            prepared.append(outcome)
    report.notes += _same_problems(prepared)
    if not prepared:
        return report
    try:
        if force and out.is_dir():
            _clear(out)
        out.mkdir(parents=True, exist_ok=True)
        _write(source, out, prepared, render)
        report.imported = [ImportedProblem(p.directory, p.source.pddl, p.source.problem_set, tuple(p.changes),
                                           tuple(p.warnings), p.planner_status, p.plan_length, p.camera, tuple(p.sizes),
                                           tuple(p.failures)) for p in prepared]
        (out / REPORT_NAME).write_text(report.dumps(), encoding="utf-8")
    except OSError as error:  # a full disk, a read-only directory
        raise InputError(f"cannot write {error.filename or out}: {error.strerror or error}") from None
    return report
