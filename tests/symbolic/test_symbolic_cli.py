"""`vilain-tamp validate` and `vilain-tamp plan`, as a user runs them."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from vilain_tamp.cli import main
from vilain_tamp.symbolic import example_problem_path


@pytest.fixture
def typo_file(tmp_path: Path) -> Path:
    text = example_problem_path("slice_and_serve").read_text().replace("(HandEmpty a_bot)", "(HandEmtpy a_bot)")
    path = tmp_path / "problem.pddl"
    path.write_text(text)
    return path


def test_validate_reports_the_typo_like_a_compiler(typo_file: Path, capsys) -> None:
    assert main(["validate", str(typo_file)]) == 1
    out = capsys.readouterr().out
    assert (
        f"{typo_file}:12:6: unknown_predicate: 'HandEmtpy' is not a predicate of domain cooking "
        "(did you mean 'HandEmpty'?)"
    ) in out


def test_validate_json(typo_file: Path, capsys) -> None:
    assert main(["validate", str(typo_file), "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["valid"] is False
    (issue,) = data["issues"]
    assert set(issue) == {"kind", "message", "line", "column", "text", "suggestion"}
    assert (issue["kind"], issue["line"], issue["column"], issue["suggestion"]) == ("unknown_predicate", 12, 6, "HandEmpty")


def test_validate_a_builtin_example_by_name(capsys) -> None:
    assert main(["validate", "slice_and_serve"]) == 0
    assert "valid problem 'slice_and_serve'" in capsys.readouterr().out
    assert main(["validate", "pick_and_place", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"valid": True, "issues": []}


def test_validate_junk_files_is_invalid_not_a_crash(tmp_path: Path, capsys) -> None:
    junk = tmp_path / "junk.pddl"
    junk.write_bytes(b"\x7fELF\x02\x01\x01\x00" * 100)
    assert main(["validate", str(junk)]) == 1
    assert "not_text" in capsys.readouterr().out
    huge = tmp_path / "huge.pddl"
    huge.write_text("(define " + "x " * 2_600_000 + ")")
    assert main(["validate", str(huge), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["issues"][0]["kind"] == "too_large"


def test_usage_errors_exit_2(tmp_path: Path, capsys) -> None:
    assert main(["validate", str(tmp_path / "missing.pddl")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["validate", "no_such_example"]) == 2
    assert "slice_and_serve" in capsys.readouterr().err  # lists the built-in problems
    assert main(["validate", str(tmp_path)]) == 2
    assert main(["validate", "pick_and_place", "--domain", str(tmp_path / "nope.pddl")]) == 2
    with pytest.raises(SystemExit) as stop:
        main(["plan", "pick_and_place", "--time-limit", "soon"])
    assert stop.value.code == 2


def test_plan_prints_a_plan_where_b_bot_equips_the_knife(capsys) -> None:
    assert main(["plan", "slice_and_serve"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "(equip_tool b_bot knife knife_holder cucumber)" in lines
    assert lines[-1].startswith("; slice_and_serve.pddl: solved, 7 steps")


def test_plan_unsolvable_json_exits_1(capsys) -> None:
    assert main(["plan", "unsolvable", "--json", "--time-limit", "20"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "unsolvable" and data["plan"] == []
    assert data["exit_code"] in (10, 11) and data["exit_meaning"]


def test_plan_an_invalid_problem_shows_the_issues(typo_file: Path, capsys) -> None:
    assert main(["plan", str(typo_file)]) == 1
    out = capsys.readouterr().out
    assert "invalid_input" in out and "did you mean 'HandEmpty'?" in out


def test_the_module_entry_point_reading_standard_input(typo_file: Path) -> None:
    completed = subprocess.run(
        [sys.executable, "-m", "vilain_tamp", "validate", "-"],
        input=typo_file.read_text(),
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert completed.returncode == 1
    assert "<stdin>:12:6: unknown_predicate: 'HandEmtpy' is not a predicate of domain cooking (did you mean 'HandEmpty'?)" in completed.stdout
