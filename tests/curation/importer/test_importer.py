"""Importing the authors' dataset layout: translations, scenes, skipped files, the written benchmark.

The fixture `tests/fixtures/vilain_dataset/` is a small dataset in the authors' layout written for
these tests (its README says what each file exercises). Everything is real: the project's
domain and strict reader, Fast Downward, the kitchen's geometry for CanNotReach.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from vilain_tamp.benchmark.dataset import list_problems, load_problem, tasks_in
from vilain_tamp.curation.importer.importer import import_dataset
from vilain_tamp.curation.importer.layout import task_for_folder
from vilain_tamp.curation.importer.pddl import TranslationFailed, translate_problem
from vilain_tamp.curation.importer.scene import Box, build_scene
from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.planner import plan
from vilain_tamp.symbolic.problem import parse_problem

FIXTURE = Path(__file__).resolve().parents[2] / "fixtures" / "vilain_dataset"
DOMAIN = load_domain()


@pytest.fixture(scope="module")
def imported(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("imported") / "bench"
    report = import_dataset(FIXTURE, out, render=False)
    return out, report.to_dict()


def _changes(report: dict, source: str) -> list[tuple[str, str, str]]:
    (problem,) = [p for p in report["problems"] if p["source"] == source]
    return [(c["what"], c["before"], c["after"]) for c in problem["changes"]]


def test_every_problem_lands_in_the_benchmark_layout(imported):
    out, report = imported
    assert [(p["source"], p["id"]) for p in report["problems"]] == [
        ("moving/problems/problem1.pddl", "pick_and_place/01"),
        ("moving/problems/problem2.pddl", "pick_and_place/02"),
        ("object_collision-dual/problems/problem1.pddl", "pick_obstacle_dual/01"),
        ("object_collision-single/success_problems/problem1.pddl", "pick_obstacle_single/01"),
        ("slicing_only/problems/problem1.pddl", "slice_food/01"),
        ("mtc_ablation_slicing_only/problems/problem1.pddl", "slice_food/02"),  # a second set, numbered after
        ("slicing/problems/problem1.pddl", "slice_and_serve/01"),
        ("reachability/success_problems/problem1.pddl", "reachability/01"),  # a task of its own
    ]
    assert tasks_in(out) == ["pick_and_place", "pick_obstacle_dual", "pick_obstacle_single", "slice_food",
                             "slice_and_serve", "reachability"]
    for problem in list_problems(root=out):
        files = {p.name for p in problem.directory.iterdir()}
        assert {"scene.json", "problem.pddl", "instruction.json"} <= files <= {
            "scene.json", "problem.pddl", "instruction.json", "observation.png", "recorded_failures"}, problem.id
        assert ("observation.png" in files) == (problem.observation == "observation.png")
        assert problem.scene().robot_names == ("a_bot", "b_bot")
    single = load_problem("pick_obstacle_single", 1, out)
    assert single.robots == ("a_bot",) and single.source == "success_problems"
    meta = json.loads((out / "pick_and_place" / "01" / "instruction.json").read_text())
    assert meta["instruction"] == "Put the apple on the plate." and meta["traps"] == [] and meta["feasible"]
    assert meta["description"].startswith("The robot has to move the 'apple'")
    assert meta["imported_from"]["observation"] == "moving/observations/problem1.png"
    assert meta["imported_from"]["problem"] == "moving/problems/problem1.pddl"


def test_a_failure_file_is_a_recorded_wrong_interpretation_of_its_problem(imported):
    out, report = imported
    assert not [p for p in report["problems"] if "failure_problems" in p["source"]]  # none is a problem of its own
    dual = load_problem("pick_obstacle_dual", 1, out)
    (failure,) = dual.recorded_failures
    assert (failure.file, failure.source) == ("recorded_failures/01.pddl", "object_collision-dual/failure_problems/problem1.pddl")
    assert failure.lacks == ("(isNotFree plate)",)  # the authors' mistakes, as they made them
    assert failure.adds == ("(CanNotReach a_bot lemon plate)",)  # two arguments: the lemon's place is the third
    text = (dual.directory / failure.file).read_text()
    parsed = parse_problem(text, DOMAIN)
    assert parsed.ok and parsed.problem.name == "pick_obstacle_dual_01_recorded_failure_1"
    assert "(isNotFree plate)" in dual.problem_path.read_text() and "isNotFree" not in text
    reach = load_problem("reachability", 1, out)
    assert [f.lacks for f in reach.recorded_failures] == [("(CanNotReach a_bot knife knife_holder)",
                                                           "(CanNotReach b_bot carrot tray)")]
    assert load_problem("pick_obstacle_single", 1, out).recorded_failures[0].source.endswith("failure_problems/problem1.pddl")
    (entry,) = [p for p in report["problems"] if p["id"] == "pick_obstacle_dual/01"]
    assert entry["recorded_failures"][0]["lacks"] == ["(isNotFree plate)"]
    # a failure file with no problem of its number: reported, and nothing else lost
    (orphan,) = [s for s in report["skipped_problems"] if s["source"] == "object_collision-dual/failure_problems/problem2.pddl"]
    assert orphan["issues"][0]["kind"] == "no_ground_truth"


def test_two_foods_on_one_plate_are_both_placed(imported):
    out, report = imported
    scene = load_problem("pick_obstacle_dual", 1, out).scene()
    cucumber, lemon = scene.item("cucumber"), scene.item("lemon")
    assert cucumber.on == lemon.on == "plate"
    assert cucumber.size[0] > scene.location("plate").size[0]  # 0.252 m long on a 0.2 m plate: it overhangs
    changes = [c for c in report["problems"][2]["changes"] if c["what"] == "placement"]
    assert "overhangs the plate's rim" in changes[0]["why"]
    x0, y0, x1, y1 = cucumber.footprint()
    lx0, ly0, lx1, ly1 = lemon.footprint()
    assert x1 <= lx0 or lx1 <= x0 or y1 <= ly0 or ly1 <= y0  # side by side, not in one another


def test_the_report_lists_every_translation(imported):
    _, report = imported
    first = _changes(report, "moving/problems/problem1.pddl")
    assert ("type_fact", "(PhysicalObject apple)", "apple - food") in first
    assert ("type_fact", "(Robot a_bot)", "a_bot - robot") in first
    assert ("object_type", "a_bot b_bot - Robot", "a_bot b_bot - robot") in first
    assert ("object_type", "apple - PhysicalObject", "apple - food") in first
    assert ("cannot_reach", "(CanNotReach a_bot knife)", "") in first  # two arguments: dropped ...
    assert ("cannot_reach", "", "(CanNotReach a_bot knife knife_holder)") in first  # ... and recomputed
    assert ("fact_added", "", "(isNotFree tray)") in first
    assert ("problem_name", "cooking", "pick_and_place_01") in first
    assert any(what == "placement" and after.startswith("apple at (") for what, _, after in first)
    second = _changes(report, "moving/problems/problem2.pddl")
    assert ("predicate_case", "handempty", "HandEmpty") in second and ("predicate_case", "at", "At") in second
    assert ("domain_name", "Cooking", "cooking") in second
    assert ("unknown_predicate", "(Registered a_bot tomato)", "") in second
    assert ("requirements", "(:requirements :strips :equality)", "(none: the domain's)") in second
    assert ("cannot_reach", "(CanNotReach a_bot knife knife_holder)", "") in second
    assert ("placement", "no box", "tomato at (0.140, 0.000) on tray, yaw 0.00") in second
    single = _changes(report, "object_collision-single/success_problems/problem1.pddl")
    assert ("robot_left_out", "b_bot - robot (no (Robot b_bot) fact)", "") in single
    assert ("requirements", "(none)", "(none: the domain's)") in single  # a negated goal, undeclared
    serve = _changes(report, "slicing/problems/problem1.pddl")
    assert ("type_fact", "(Location bowl)", "bowl - location") in serve  # untyped :objects, typed by facts
    assert ("cannot_reach", "(CanNotReach b_bot cucumber)", "") in serve
    counts = report["changes_by_kind"]
    assert counts["type_fact"] == 32 and counts["robot_left_out"] == 1
    assert sum(counts.values()) == sum(len(p["changes"]) for p in report["problems"])


def test_bad_files_are_reported_and_skipped_and_nothing_else_is_lost(imported):
    _, report = imported
    skipped = {s["source"]: s["issues"] for s in report["skipped_problems"]}
    assert sorted(skipped) == ["moving/problems/problem3.pddl", "object_collision-dual/failure_problems/problem2.pddl",
                               "slicing/problems/problem2.pddl", "slicing/problems/problem3.pddl"]
    (broken,) = skipped["moving/problems/problem3.pddl"]
    assert (broken["kind"], broken["line"], broken["column"]) == ("syntax", 11, 9)
    assert "'(At lemon tray' is not closed" in broken["message"]
    (durian,) = skipped["slicing/problems/problem2.pddl"]
    assert durian["kind"] == "unknown_food" and "durian" in durian["message"]
    (sliced,) = skipped["slicing/problems/problem3.pddl"]  # the strict reader's issue, in the translated text
    assert (sliced["kind"], sliced["stage"]) == ("unknown_predicate", "translated")
    assert "did you mean 'isSliced'?" in sliced["message"]
    translated = [s for s in report["skipped_problems"] if s["source"].endswith("slicing/problems/problem3.pddl")][0]
    assert translated["translated"].splitlines()[sliced["line"] - 1].strip() == "(Sliced carrot)"
    notes = {(n["file"], n["kind"]) for n in report["notes"]}
    assert ("domain.pddl", "ignored") in notes and ("slice_food", "renumbered") in notes
    assert ("slice_food/02", "same_problem") in notes  # the ablation's problem is slicing_only's, in this kitchen
    assert not [n for n in report["notes"] if n["kind"] == "unrecognised_task"]


def test_written_problems_parse_and_fast_downward_solves_them(imported):
    out, report = imported
    for problem in list_problems(root=out):
        text = problem.problem_path.read_text()
        parsed = parse_problem(text, DOMAIN)
        assert parsed.ok, (problem.id, parsed.issues)
        assert parsed.problem.domain_name == "cooking" and parsed.problem.name == f"{problem.task}_{problem.number:02d}"
        result = plan(DOMAIN, text)
        assert result.solved, (problem.id, result.status)
        (entry,) = [p for p in report["problems"] if p["id"] == problem.id]
        assert entry["planner_status"] == "solved" and entry["plan_length"] == len(result.steps)
    single = load_problem("pick_obstacle_single", 1, out).ground_truth()
    assert [n for n, t in single.objects.items() if t == "robot"] == ["a_bot"]
    assert "(CanNotReach a_bot knife knife_holder)" in (out / "slice_and_serve/01/problem.pddl").read_text()


def test_boxes_place_foods_where_the_authors_image_shows_them(imported):
    out, _ = imported
    scene = load_problem("pick_obstacle_single", 1, out).scene()
    apple, tomato = scene.item("apple"), scene.item("tomato")
    assert apple.on == "tray" and apple.pose.xyz[1] < -0.05  # left of the tray's middle in their image: towards a_bot
    assert tomato.on == "plate" and abs(tomato.pose.xyz[0] - 0.42) < 0.01  # near the plate's centre
    cucumber = load_problem("slice_and_serve", 1, out).scene().item("cucumber")
    assert cucumber.pose.xyz[:2] == (0.14, 0.0) and abs(cucumber.pose.yaw - 1.570796) < 1e-6  # no box: tray's centre


def test_the_same_input_gives_the_same_files(imported, tmp_path: Path):
    out, _ = imported
    again = tmp_path / "again"
    import_dataset(FIXTURE, again, render=False)
    first = sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file())
    assert first == sorted(p.relative_to(again) for p in again.rglob("*") if p.is_file())
    for rel in first:
        assert (out / rel).read_bytes() == (again / rel).read_bytes(), rel


def test_task_folder_names_in_reasonable_spellings():
    assert task_for_folder("PickAndPlace") == task_for_folder("pick-and-place") == "pick_and_place"
    assert task_for_folder("moving") == "pick_and_place"
    assert task_for_folder("object_collision-dual") == task_for_folder("Pick_Obstacle_Dual_Arm") == "pick_obstacle_dual"
    assert task_for_folder("object_collision-single") == "pick_obstacle_single"
    assert task_for_folder("slicing_only") == task_for_folder("SliceFood") == "slice_food"
    assert task_for_folder("slicing") == task_for_folder("slice-and-serve") == "slice_and_serve"
    assert task_for_folder("mtc_ablation_slicing_only") == "slice_food"
    assert task_for_folder("reachability") == "reachability" and task_for_folder("shopping") is None


PROBLEM = """(define (problem p) (:domain cooking)
  (:objects a_bot - Robot apple - PhysicalObject {extra} tray - Location)
  (:init (HandEmpty a_bot) (At apple tray) {init})
  (:goal (and (At apple tray))))"""


def test_an_object_of_two_types_or_none_is_a_clear_error():
    text = PROBLEM.format(extra="", init="(Tool apple)")
    with pytest.raises(TranslationFailed) as failed:
        translate_problem(text, "t/problems/problem1.pddl", DOMAIN)
    (issue,) = failed.value.issues
    assert issue.kind == "conflicting_types" and "'apple' has two types" in issue.message
    assert "declared 'food' in :objects (line 2)" in issue.message and "'tool' by (Tool apple) at line 3" in issue.message
    text = PROBLEM.format(extra="knife - object", init="")  # `object` says nothing, and no fact does either
    with pytest.raises(TranslationFailed) as failed:
        translate_problem(text, "t/problems/problem1.pddl", DOMAIN)
    (issue,) = failed.value.issues
    assert issue.kind == "untyped_object" and "'knife' has no type" in issue.message
    assert (issue.line, issue.column) == (2, text.splitlines()[1].index("knife") + 1)


def test_unsupported_forms_point_at_their_text():
    text = PROBLEM.format(extra="", init="(not (HandEmpty a_bot))").replace("(and (At apple tray))", "(or (At apple tray))")
    with pytest.raises(TranslationFailed) as failed:
        translate_problem(text, "f.pddl", DOMAIN)
    assert [(i.kind, i.line) for i in failed.value.issues] == [("unsupported_fact", 3), ("unsupported_goal", 4)]


def test_foods_and_locations_this_kitchen_lacks():
    text = PROBLEM.format(extra="", init="").replace("tray - Location", "tray shelf - Location")
    translation = translate_problem(text, "f.pddl", DOMAIN)
    with pytest.raises(Exception) as refused:
        build_scene(translation, {}, "x")
    assert "this kitchen has no location 'shelf'" in str(refused.value)
    apple2 = translate_problem(PROBLEM.format(extra="apple2 - PhysicalObject", init="(At apple2 tray)"), "f.pddl", DOMAIN)
    scene, changes = build_scene(apple2, {"apple2": Box(0.5, 0.5, 0.52, 0.55), "tray": Box(0.4, 0.4, 0.6, 0.6)}, "x")
    assert scene.item("apple2").size == scene.item("apple").size  # an apple2 is an apple
    assert [c.what for c in changes] == ["placement", "placement"]


def test_unreadable_files_are_named(tmp_path: Path):
    source = tmp_path / "data"
    shutil.copytree(FIXTURE / "moving", source / "PickAndPlace")
    (source / "PickAndPlace" / "instructions" / "problem2.txt").write_bytes(b"Put the tomato \xff in the bowl.\n")
    (source / "PickAndPlace" / "bboxes" / "problem1.json").write_text('[["apple", [0.5, 0.8, 0.54, 0.88]],]')
    report = import_dataset(source, tmp_path / "out", render=False).to_dict()
    skipped = {s["source"]: s["issues"][0] for s in report["skipped_problems"]}
    assert skipped["PickAndPlace/problems/problem2.pddl"]["kind"] == "not_utf8"
    assert skipped["PickAndPlace/problems/problem2.pddl"]["file"] == "PickAndPlace/instructions/problem2.txt"
    (first,) = [p for p in report["problems"] if p["source"] == "PickAndPlace/problems/problem1.pddl"]
    (warning,) = [w for w in first["warnings"] if w["kind"] != "no_boxes"]  # render=False: no boxes.json
    assert (warning["file"], warning["kind"], warning["line"]) == ("PickAndPlace/bboxes/problem1.json", "bad_json", 1)


def test_paths_that_cannot_be_used(tmp_path: Path):
    with pytest.raises(InputError, match="no such directory"):
        import_dataset(tmp_path / "missing", tmp_path / "out")
    with pytest.raises(InputError, match="not a directory"):
        import_dataset(FIXTURE / "README.md", tmp_path / "out")
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "mine.txt").write_text("keep me")
    with pytest.raises(InputError, match="is not empty"):
        import_dataset(FIXTURE, tmp_path / "full")
    report = import_dataset(FIXTURE / "slicing", tmp_path / "full", force=True, render=False)  # one task folder
    assert [p.id for p in report.imported] == ["slice_and_serve/01"]
    assert (tmp_path / "full" / "mine.txt").read_text() == "keep me"
    with pytest.raises(InputError, match="must not contain one another"):
        import_dataset(FIXTURE, FIXTURE / "out")
    with pytest.raises(InputError, match="no such benchmark directory"):
        list_problems(root=tmp_path / "nowhere")
