"""Count what the linters find, per package: ruff's findings and mypy's errors.

The configuration is pyproject.toml's ([tool.ruff], [tool.mypy]): mypy checks every package at
the configured level and contract, symbolic and motion with every --strict flag, so the mypy
column of those three is the strict count. Tests, benchmarks and scripts are linted by ruff only.

    python scripts/lint_counts.py                      # ruff and mypy of this interpreter
    python scripts/lint_counts.py --python .venv/bin/python   # mypy reads that environment's packages

Exit status 0 when nothing is found, 1 otherwise (a table is printed either way).
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUFF_PATHS = ("src", "tests", "benchmarks", "scripts")
STRICT = {"contract", "symbolic", "motion"}
_MYPY_LINE = re.compile(r"^(?P<path>[^:]+):\d+(?::\d+)?: error: .*\[(?P<code>[a-z-]+)\]$")


def package_of(path: str) -> str:
    """`world` for src/vilain_tamp/world/..., `tests/world` for tests/world/..., `benchmarks` for benchmarks/..."""
    parts = Path(path).as_posix().split("/")
    if parts[:2] == ["src", "vilain_tamp"]:
        return parts[2] if len(parts) > 3 else "<root>"
    if parts[0] == "tests" and len(parts) > 2:
        return "tests/" + parts[1]
    return parts[0]


def ruff_counts() -> Counter[str]:
    run = subprocess.run([sys.executable, "-m", "ruff", "check", "--output-format", "json", *RUFF_PATHS],
                         cwd=ROOT, capture_output=True, text=True)
    if run.returncode not in (0, 1):
        sys.exit(f"ruff failed: {run.stderr.strip()}")
    return Counter(package_of(str(Path(item["filename"]).relative_to(ROOT))) for item in json.loads(run.stdout))


def mypy_counts(python: str | None) -> Counter[str]:
    command = [sys.executable, "-m", "mypy", "--no-error-summary", "--hide-error-context"]
    if python:
        command += ["--python-executable", python]
    run = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    if run.returncode not in (0, 1):
        sys.exit(f"mypy failed: {run.stderr.strip() or run.stdout.strip()}")
    found: Counter[str] = Counter()
    for line in run.stdout.splitlines():
        match = _MYPY_LINE.match(line)
        if match:
            found[package_of(match["path"])] += 1
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--python", help="the environment whose packages mypy reads (default: this one)")
    args = parser.parse_args(argv)
    ruff, mypy = ruff_counts(), mypy_counts(args.python)
    packages = sorted(p.name for p in (ROOT / "src" / "vilain_tamp").iterdir()
                      if p.is_dir() and (p / "__init__.py").is_file()) + ["<root>"]
    others = sorted(set(ruff) - set(packages))
    print(f"{'package':<22}{'ruff':>6}{'mypy':>6}  level")
    for name in packages + others:
        level = "strict" if name in STRICT else ("configured" if name in packages else "-")
        shown = str(mypy[name]) if name in packages else "-"
        print(f"{name:<22}{ruff[name]:>6}{shown:>6}  {level}")
    print(f"{'total':<22}{sum(ruff.values()):>6}{sum(mypy.values()):>6}")
    return 0 if not ruff and not mypy else 1


if __name__ == "__main__":
    sys.exit(main())
