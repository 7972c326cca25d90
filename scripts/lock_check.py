"""Compare requirements.lock with pyproject.toml and with what is installed.

`make test` runs tests/test_lock.py, which uses the first two checks; `scripts/setup.sh` uses
`--extraneous` to remove what an earlier lock installed and this one no longer has, and
`make test-latest` prints `--installed` to show which newer releases it is testing.

    python scripts/lock_check.py --pyproject     # requirements the lock does not satisfy (exit 1 if any)
    python scripts/lock_check.py --installed     # installed versions that differ from the lock
    python scripts/lock_check.py --extraneous    # installed distributions the lock does not list
"""

from __future__ import annotations

import argparse
import re
import sys
import tomllib
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from packaging.markers import Marker, default_environment
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements.lock"
PYPROJECT = ROOT / "pyproject.toml"
BUILD_INPUT = ROOT / "requirements" / "build.in"
#: our own distribution, installed editable from the source tree and so never in the lock
SELF = "vilain-tamp"
#: the extras `make` installs, so the lock must satisfy them
LOCKED_EXTRAS = ("test",)

_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;\\]+)\s*(?:;\s*([^\\]+?))?\s*\\?$")


@dataclass(frozen=True)
class Pin:
    """One locked distribution: its canonical name, exact version and the marker it applies under."""

    name: str
    version: str
    marker: str | None
    hashes: int

    def applies(self) -> bool:
        if self.marker is None:
            return True
        return Marker(self.marker).evaluate()


def read_lock(path: Path = LOCK) -> dict[str, Pin]:
    """The pins of a `uv pip compile --generate-hashes` file; ValueError names a line that does not read."""
    heads: list[tuple[str, str, str | None]] = []
    hashes: dict[str, int] = {}
    for number, raw in enumerate(path.read_text().splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if line.startswith("--hash="):
            if not heads:
                raise ValueError(f"{path.name}:{number}: a hash before any pin")
            hashes[heads[-1][0]] += 1
            continue
        match = _PIN.match(line)
        if match is None:
            raise ValueError(f"{path.name}:{number}: expected NAME==VERSION [; MARKER] \\, got {line[:80]!r}")
        name = canonicalize_name(match.group(1))
        if name in hashes:
            raise ValueError(f"{path.name}:{number}: {name} is pinned twice")
        heads.append((name, match.group(2), match.group(3)))
        hashes[name] = 0
    return {name: Pin(name, version, marker, hashes[name]) for name, version, marker in heads}


def project_requirements() -> list[Requirement]:
    """What pyproject.toml asks for (dependencies, the locked extras, the build system) and build.in."""
    project = tomllib.loads(PYPROJECT.read_text())
    texts = list(project["project"]["dependencies"])
    for extra in LOCKED_EXTRAS:
        texts += project["project"]["optional-dependencies"][extra]
    texts += project["build-system"]["requires"]
    for line in BUILD_INPUT.read_text().splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            texts.append(line.strip())
    return [Requirement(text) for text in texts]


def lock_disagreements(pins: dict[str, Pin]) -> list[str]:
    """Each requirement the lock leaves out or pins outside its range, and each pin without hashes."""
    problems = []
    for requirement in project_requirements():
        if requirement.marker is not None and not requirement.marker.evaluate(default_environment()):
            continue
        name = canonicalize_name(requirement.name)
        pin = pins.get(name)
        if pin is None:
            problems.append(f"{requirement} is not in requirements.lock")
        elif not requirement.specifier.contains(pin.version, prereleases=True):
            problems.append(f"requirements.lock pins {name}=={pin.version}, outside pyproject.toml's {requirement}")
    problems += [f"{pin.name}=={pin.version} has no hash" for pin in pins.values() if pin.hashes == 0]
    return problems


def installed_versions() -> dict[str, str]:
    return {canonicalize_name(dist.metadata["Name"]): dist.version for dist in metadata.distributions()
            if dist.metadata["Name"]}


def installed_differences(pins: dict[str, Pin]) -> list[str]:
    """Locked distributions that are missing or installed at another version (for this platform)."""
    installed = installed_versions()
    differences = []
    for pin in pins.values():
        if not pin.applies():
            continue
        have = installed.get(pin.name)
        if have != pin.version:
            differences.append(f"{pin.name}: locked {pin.version}, installed {have or 'nothing'}")
    return differences


def extraneous(pins: dict[str, Pin]) -> list[str]:
    """Installed distributions that the lock does not list (left over from an earlier lock or by hand)."""
    return sorted(name for name in installed_versions() if name not in pins and name != SELF)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--pyproject", action="store_true")
    group.add_argument("--installed", action="store_true")
    group.add_argument("--extraneous", action="store_true")
    args = parser.parse_args(argv)
    try:
        pins = read_lock()
    except (OSError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if args.extraneous:
        print("\n".join(extraneous(pins)))
        return 0
    lines = lock_disagreements(pins) if args.pyproject else installed_differences(pins)
    print("\n".join(lines) if lines else "none")
    return 1 if lines and args.pyproject else 0


if __name__ == "__main__":
    sys.exit(main())
