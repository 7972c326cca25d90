"""`dataset generate`: same seed, same bytes; the output reads as a benchmark; labels hold on re-planning."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from vilain_tamp.cli import main  # noqa: E402
from vilain_tamp.curation.generate.params import GENERATED_TASKS, TRAPS, Params  # noqa: E402


def _files(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_generate_is_deterministic_whatever_the_workers_listable_and_labelled(tmp_path: Path, capsys) -> None:
    first, second = tmp_path / "a", tmp_path / "b"
    for out, workers in ((first, "1"), (second, "2")):
        assert main(["dataset", "generate", "--task", "pick_and_place", "--n", "2", "--seed", "7", "--traps", "all",
                     "--workers", workers, "--out", str(out)]) == 0
    files = _files(first)
    assert files == _files(second)
    for number in ("01", "02"):
        for name in ("scene.json", "instruction.json", "problem.pddl", "boxes.json", "generated.json"):
            assert f"pick_and_place/{number}/{name}" in files
    capsys.readouterr()
    assert main(["dataset", "list", "--benchmark", str(first)]) == 0
    listed = capsys.readouterr().out
    assert "; 2 problems" in listed and listed.count("pick_and_place") == 2

    from vilain_tamp.benchmark.dataset import load_problem
    from vilain_tamp.curation.generate.generator import budget_for
    from vilain_tamp.curation.generate.label import LABELS, label_problem
    from vilain_tamp.symbolic.domain import load_domain

    metas = [json.loads(files[f"pick_and_place/{n}/generated.json"]) for n in ("01", "02")]
    assert all(m["label"] in LABELS and m["parameters"]["seed"] == 7 for m in metas)
    instructions = [json.loads(files[f"pick_and_place/{n}/instruction.json"]) for n in ("01", "02")]
    for meta, instruction in zip(metas, instructions):  # the traps built are said in both files
        assert all(trap["how"] in instruction["traps"] for trap in meta["traps"])
    problem = load_problem("pick_and_place", 1, first)
    assert len(problem.paraphrases) == 2 and problem.instruction not in problem.paraphrases
    params = Params.from_dict(metas[0]["parameters"])
    domain = load_domain()
    again = label_problem(domain, problem.ground_truth(domain), problem.scene(), budget_for(params), problem.instruction)
    assert again.label == metas[0]["label"]
    report = json.loads(files["generate_report_pick_and_place.json"])
    assert sum(report["labels"].values()) == 2 and "workers" not in json.dumps(report)


def test_generate_refuses_unknown_tasks_shapes_and_traps_in_one_line(tmp_path: Path, capsys) -> None:
    for bad, words in ((["--task", "cook_dinner"], ("no task 'cook_dinner'", "slice_and_serve")),
                       (["--shapes", "sphere,cube"], ("--shapes", "'cube'", "capsule, ellipsoid, sphere")),
                       (["--traps", "reach,lava"], ("--traps", "'lava'", "arm-collision", "occupied"))):
        argv = ["dataset", "generate", "--task", "pick_and_place", "--n", "1", "--out", str(tmp_path / "x"), *bad]
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
        assert all(word in err for word in words), (bad, err)
    assert not (tmp_path / "x").exists()


def test_generate_refuses_bad_budgets_and_counts_in_one_line(tmp_path, capsys):
    from vilain_tamp.cli import main

    for bad in (["--motion-s", "nan"], ["--motion-s", "-1"], ["--n", "99999"], ["--foods", "3..1"], ["--workers", "0"]):
        argv = ["dataset", "generate", "--task", "pick_and_place", "--n", "1", "--out", str(tmp_path / "g"), *bad]
        try:
            code = main(argv)
        except SystemExit as stop:  # argparse's own refusals leave through SystemExit(2)
            code = stop.code
        err = capsys.readouterr().err
        assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err, (bad, err)
    assert not (tmp_path / "g").exists()  # nothing written


@pytest.mark.parametrize("task", GENERATED_TASKS)
def test_each_task_generates_a_labelled_problem_the_benchmark_reader_reads(task: str, tmp_path: Path) -> None:
    from vilain_tamp.benchmark.dataset import list_problems
    from vilain_tamp.curation.generate.generator import generate
    from vilain_tamp.curation.generate.label import LABELS

    report = generate(Params(task, 1, 3, traps=TRAPS), tmp_path, render=False, workers=1)
    assert [row["id"] for row in report["problems"]] == [f"{task}/01"] and report["problems"][0]["label"] in LABELS
    (problem,) = list_problems(task, tmp_path)
    assert problem.label == report["problems"][0]["label"] and len(problem.paraphrases) == 2
    assert (problem.robots is not None and len(problem.robots) == 1) == (task == "pick_obstacle_single")
    assert problem.ground_truth().goal
