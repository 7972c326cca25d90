"""Arguments are checked at the door: one error line, exit code 2, no traceback, no usage dump.

Every case goes through `vilain_tamp.cli.main`, as the console script does; a case that reached
the code behind the door (a traceback, a sweep started, a plan searched) fails the test.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from vilain_tamp.cli import main

os.environ.setdefault("MUJOCO_GL", "egl")

PROBLEM = ("--task", "pick_and_place", "--problem", "1")
LONG = "Put the apple on the plate, please. " * 180  # 6.5 KB
NONSENSE = "juggle the apples " * 400  # 7 KB the rules interpreter cannot read


@pytest.fixture(autouse=True)
def _no_endpoints(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL"):
        monkeypatch.delenv(name, raising=False)


def cli(capsys: pytest.CaptureFixture, *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except SystemExit as stop:  # argparse leaves through SystemExit, with our one line printed
        code = stop.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def one_error_line(capsys: pytest.CaptureFixture, *argv: str) -> str:
    code, out, err = cli(capsys, *argv)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, (code, out, err)
    assert "usage:" not in err and "Traceback" not in err
    assert len(lines[0]) < 400, lines[0]
    return lines[0]


@pytest.mark.parametrize("command", [
    ("run", *PROBLEM), ("tamp", "pick_and_place", "--scene", "pick_place_apple"), ("demo",),
    ("eval", "--tasks", "pick_and_place", "--out", "OUT"), ("execute", *PROBLEM),
])
def test_a_negative_seed_is_refused_at_the_door(capsys, tmp_path: Path, command: tuple[str, ...]) -> None:
    argv = [str(tmp_path / "out") if item == "OUT" else item for item in command]
    line = one_error_line(capsys, *argv, "--seed", "-1")
    assert line == f"vilain-tamp {command[0]}: error: --seed: expected a non-negative integer, got -1"
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("command", [("run", *PROBLEM), ("tamp", "pick_and_place", "--scene", "pick_place_apple")])
@pytest.mark.parametrize("value", ["nan", "inf", "-1", "0", "soon"])
def test_a_motion_budget_must_be_a_positive_number_of_seconds(capsys, command: tuple[str, ...], value: str) -> None:
    line = one_error_line(capsys, *command, "--motion-time", value)
    assert line.startswith(f"vilain-tamp {command[0]}: error: --motion-time: expected a positive number of seconds")
    assert line.endswith(f"got {value}")


@pytest.mark.parametrize("command", [("run", *PROBLEM), ("tamp", "pick_and_place", "--scene", "pick_place_apple"),
                                     ("eval", "--tasks", "pick_and_place", "--out", "OUT")])
@pytest.mark.parametrize("value", ["0", "-5", "1.5", "many"])
def test_a_counted_motion_budget_must_be_a_whole_number_of_queries(capsys, tmp_path: Path, command: tuple[str, ...],
                                                                   value: str) -> None:
    argv = [str(tmp_path / "out") if item == "OUT" else item for item in command]
    line = one_error_line(capsys, *argv, "--motion-queries", value)
    assert line.startswith(f"vilain-tamp {command[0]}: error: --motion-queries: expected a whole number of at least 1")


@pytest.mark.parametrize("argv, message", [
    (("run", *PROBLEM, "--max-cp", "-1"), "--max-cp: expected a non-negative integer, got -1"),
    (("run", *PROBLEM, "--max-cp", "99999999999999999999"), "--max-cp: expected a whole number from 0 to 100"),
    (("run", *PROBLEM, "--icl", "-2"), "--icl: expected a non-negative integer, got -2"),
    (("run", "--task", "pick_and_place", "--problem", "0"), "--problem: expected a whole number of at least 1, got 0"),
    (("run", *PROBLEM, "--paraphrase", "-1"), "--paraphrase: expected a whole number of at least 1, got -1"),
    (("demo", "--seed", "99999999999999999999999"), "--seed: expected a non-negative integer of at most 4294967295"),
    (("dataset", "show", "pick_and_place", "-1"), "N: expected a whole number of at least 1, got -1"),
    (("plan", "pick_and_place", "--time-limit", "1e300"), "--time-limit: expected a positive number of seconds"),
    (("plan", "pick_and_place", "--memory-limit", "99999999999999999"), "--memory-limit: expected a whole number"),
    (("eval", "--out", "OUT", "--samples", "0"), "--samples: expected a whole number of at least 1, got 0"),
    (("eval", "--out", "OUT", "--workers", "two"), "--workers: expected a whole number of at least 1, got two"),
    (("eval", "--out", "OUT", "--max-cp", "0,x"), "--max-cp: expected comma-separated whole numbers"),
    (("execute", *PROBLEM, "--fps", "inf"), "--fps: expected a positive number (at most 1000), got inf"),
])
def test_counts_budgets_and_limits(capsys, tmp_path: Path, argv: tuple[str, ...], message: str) -> None:
    argv = tuple(str(tmp_path / "out") if item == "OUT" else item for item in argv)
    line = one_error_line(capsys, *argv)
    command = " ".join(argv[:2]) if argv[0] == "dataset" else argv[0]
    assert line.startswith(f"vilain-tamp {command}: error: {message}"), line
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("argv, message", [
    (("run", *PROBLEM, "--out", "/dev/null/x"), "--out: /dev/null is not a directory"),
    (("demo", "--out", ""), "--out: expected a path, got ''"),
    (("eval", "--tasks", "pick_and_place", "--out", ""), "--out: expected a path, got ''"),
    (("validate", "a" * 5000), "PROBLEM: the path 'aaaa"),
    (("validate", "b" * 300), "PROBLEM: the name 'bbbb"),
    (("validate", "pick_and_place", "--domain", "no/such/domain.pddl"), "--domain: no/such/domain.pddl: no such file"),
    (("validate", "x\x00y"), "PROBLEM: a path cannot contain a NUL character"),
    (("render", "pick_place_apple", "--out", ""), "--out: expected a path, got ''"),
    (("run", *PROBLEM, "--model-config", "missing.toml"), "--model-config: missing.toml: no such file"),
    (("dataset", "import", "src", "--out", "OUTFILE"), "is a file, not a directory"),
])
def test_paths(capsys, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, argv: tuple[str, ...], message: str) -> None:
    monkeypatch.chdir(tmp_path)  # an empty --out must not mean "here"
    (tmp_path / "afile").write_text("x")
    argv = tuple(str(tmp_path / "afile") if item == "OUTFILE" else item for item in argv)
    line = one_error_line(capsys, *argv)
    assert line.startswith(f"vilain-tamp {argv[0]}") and ": error: " in line and message in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


def test_a_port_is_checked_like_the_other_numbers() -> None:
    import argparse

    from vilain_tamp.cli.arguments import port

    assert port("8080") == 8080
    for bad in ("0", "65536", "-1", "http"):
        with pytest.raises(argparse.ArgumentTypeError, match="expected a port number from 1 to 65535"):
            port(bad)


def test_a_value_that_starts_with_a_dash_is_taken_as_the_value(capsys) -> None:
    # The rules interpreter reads "-x" and says it did not understand it: the value got through.
    line = one_error_line(capsys, "run", "--scene", "pick_place_apple", "--instruction", "-x", "--max-cp", "0")
    assert "did not understand" in line and "expected one argument" not in line
    line = one_error_line(capsys, "tamp", "pick_and_place", "--scene", "pick_place_apple", "--seed", "-5")
    assert line.endswith("--seed: expected a non-negative integer, got -5")


def test_an_option_where_a_value_belongs_says_how_to_pass_it(capsys) -> None:
    line = one_error_line(capsys, "run", "--scene", "pick_place_apple", "--instruction", "--json")
    assert line == ("vilain-tamp run: error: --instruction: expected a value; to pass one that starts with '-', "
                    "write --instruction=VALUE")


def test_long_and_multi_line_values_are_shortened_in_messages(capsys) -> None:
    line = one_error_line(capsys, "run", *PROBLEM, "--bogus", LONG)
    assert line.startswith("vilain-tamp run: error: unrecognized arguments: --bogus 'Put the apple")
    assert f"({len(LONG):,} characters)" in line
    line = one_error_line(capsys, "run", "--task", LONG, "--problem", "1")
    assert "characters)" in line
    line = one_error_line(capsys, "run", "--scene", "pick_place_apple", "--instruction", "put the\napple nowhere\n",
                          "--max-cp", "0")
    assert "did not understand" in line
    code, out, err = cli(capsys, "run", "--scene", "pick_place_apple", "--instruction", NONSENSE, "--max-cp", "0")
    (line,) = err.strip().splitlines()
    assert code == 2 and line.startswith("vilain-tamp run: error: cannot read the instruction 'juggle the apples")
    assert "characters)" in line and len(line) < 400
    assert out == f"pick_place_apple: {NONSENSE[:200]}… ({len(NONSENSE):,} characters)\n"  # the echo is cut too


def test_help_still_prints_the_usage(capsys) -> None:
    code, out, err = cli(capsys, "run", "--help")
    assert code == 0 and out.startswith("usage: vilain-tamp run") and "--motion-time" in out and err == ""
    code, out, _ = cli(capsys, "--help")
    assert code == 0 and "validate" in out and "eval" in out


def test_help_and_the_parser_load_no_physics_planner_or_model_client():
    """`vilain-tamp --help` (and building the parser every command starts with) imports none of
    MuJoCo, OMPL, unified-planning, the model client or numpy: a command pays for what it uses."""
    import subprocess
    import sys

    code = ("import sys, vilain_tamp.cli as c; c.build_parser(); "
            "print(sorted(k for k in ('mujoco', 'ompl', 'unified_planning', 'openai', 'numpy', 'viser') if k in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
