"""A benchmark directory with a recorded wrong interpretation, made from the packaged benchmark.

`with_recorded_failure` copies one packaged problem into a new benchmark directory and keeps
beside it, as the importer keeps the authors' failure_problems/ files (recorded_failures/01.pddl,
named in instruction.json), its ground truth with some initial facts left out: the kind of
mistake the authors recorded (an `isNotFree` missing).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from vilain_tamp.benchmark.dataset import load_problem


def with_recorded_failure(root: Path, task: str, number: int, lacks: tuple[str, ...]) -> Path:
    """`root`, a benchmark holding the packaged problem `task`/`number` with one recorded failure
    that lacks the facts `lacks` (each a line of the ground truth, such as "(isNotFree plate)")."""
    source = load_problem(task, number)
    folder = root / task / f"{number:02d}"
    shutil.copytree(source.directory, folder)
    truth = source.problem_path.read_text(encoding="utf-8")
    kept = [line for line in truth.splitlines() if line.strip() not in lacks]
    assert len(kept) == len(truth.splitlines()) - len(lacks), "every fact left out is a line of the ground truth"
    (folder / "recorded_failures").mkdir()
    (folder / "recorded_failures" / "01.pddl").write_text("\n".join(kept) + "\n", encoding="utf-8")
    meta = json.loads((folder / "instruction.json").read_text(encoding="utf-8"))
    meta["recorded_failures"] = [{"problem": "recorded_failures/01.pddl", "source": "written for the tests",
                                  "lacks": list(lacks), "adds": []}]
    (folder / "instruction.json").write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    return root


def crowd_location(root: Path, task: str, number: int, location: str, diameter: float, shift: float) -> None:
    """Make `location` of the copied problem a saucer of `diameter` (m) with its occupant moved
    `shift` (m) off its middle along x, so that no second object has room there: in the packaged
    kitchen a food fits beside the obstacle on the plate, and a recorded wrong interpretation that
    forgets the plate is taken would verify (the authors' plate held a cucumber too long for that)."""
    path = root / task / f"{number:02d}" / "scene.json"
    scene = json.loads(path.read_text(encoding="utf-8"))
    for entry in scene["locations"]:
        if entry["name"] == location:
            entry["size"] = [diameter, diameter, entry["size"][2]]
    for item in scene["items"]:
        if item.get("on") == location:
            item["pose"]["xyz"][0] += shift
    path.write_text(json.dumps(scene, indent=2) + "\n", encoding="utf-8")
