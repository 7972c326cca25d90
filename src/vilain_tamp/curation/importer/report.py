"""What `dataset import` did, as data: every translation, every problem skipped and why.

The importer records each change it makes to the authors' files as a `Change` (file, what,
before, after, why) and each thing it could not use as an `ImportIssue` (file, kind, message,
line and column when known). The text summary and `import_report.json` are both rendered from
these records, never the other way round. Paths are relative to the imported directory, so the
same input gives the same report byte for byte wherever it lies.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from vilain_tamp.curation.importer.sizes import CameraFit, SizeEstimate

REPORT_NAME = "import_report.json"


@dataclass(frozen=True)
class Change:
    """One translation of the authors' dialect into this project's (or a decision the importer took)."""

    file: str
    what: str  # type_fact, object_type, cannot_reach, fact_added, placement, ...
    before: str
    after: str
    why: str = ""

    def render(self) -> str:
        before = self.before or "(nothing)"
        after = self.after or "(removed)"
        return f"{self.what}: {before} -> {after}" + (f"  [{self.why}]" if self.why else "")


@dataclass(frozen=True)
class FailureAttachment:
    """A failure file attached to its problem: where it goes, its text, how it differs."""

    file: str  # relative to the imported problem's folder
    source: str  # the authors' file, relative to the imported directory
    text: str
    lacks: tuple[str, ...]
    adds: tuple[str, ...]
    changes: tuple[Change, ...]

    def meta(self) -> dict:
        return {"problem": self.file, "source": self.source, "lacks": list(self.lacks), "adds": list(self.adds)}

    def to_dict(self) -> dict:
        return {**self.meta(), "changes": [vars(c) for c in self.changes]}


@dataclass(frozen=True)
class ImportIssue:
    """Something the importer could not use: a skipped problem's reason, a warning, or a note.

    `stage` says which text `line`/`column` point into: the authors' file ("source") or the
    translated problem ("translated", the text of `SkippedProblem.translated`).
    """

    file: str
    kind: str
    message: str
    line: int | None = None
    column: int | None = None
    stage: str = "source"

    def render(self) -> str:
        where = self.file + (" (translated)" if self.stage == "translated" else "")
        if self.line is not None:
            where += f":{self.line}" + (f":{self.column}" if self.column is not None else "")
        return f"{where}: {self.kind}: {self.message}"


@dataclass(frozen=True)
class ImportedProblem:
    """A problem written to the output: where it came from, what changed, what the planner said."""

    id: str  # task/NN in the output
    source: str  # the authors' problem file, relative to the imported directory
    problem_set: str  # problems, success_problems or failure_problems
    changes: tuple[Change, ...]
    warnings: tuple[ImportIssue, ...] = ()
    planner_status: str = ""  # Fast Downward on the translated ground truth: solved, unsolvable, ...
    plan_length: int | None = None
    camera: CameraFit | None = None  # fitted to the authors' photo's reference boxes
    sizes: tuple[SizeEstimate, ...] = ()  # every food's size from its box
    recorded_failures: tuple[FailureAttachment, ...] = ()  # the authors' failure_problems/ files, attached

    def to_dict(self) -> dict[str, Any]:
        return {"id": self.id, "source": self.source, "problem_set": self.problem_set,
                "planner_status": self.planner_status, "plan_length": self.plan_length,
                "changes": [asdict(c) for c in self.changes], "warnings": [asdict(w) for w in self.warnings],
                "camera": self.camera.to_dict() if self.camera else None,
                "size_estimates": [e.to_dict() for e in self.sizes],
                "recorded_failures": [f.to_dict() for f in self.recorded_failures]}


@dataclass(frozen=True)
class SkippedProblem:
    """A problem that could not be imported; nothing else is lost because of it."""

    source: str
    task: str | None
    issues: tuple[ImportIssue, ...]
    changes: tuple[Change, ...] = ()  # the translations made before it failed
    translated: str = ""  # the translated text, when the strict reader refused it

    def to_dict(self) -> dict[str, Any]:
        data: dict[str, Any] = {"source": self.source, "task": self.task, "issues": [asdict(i) for i in self.issues],
                                "changes": [asdict(c) for c in self.changes]}
        if self.translated:
            data["translated"] = self.translated
        return data


@dataclass
class ImportReport:
    """The whole import: problems written, problems skipped, notes on the layout."""

    imported: list[ImportedProblem] = field(default_factory=list)
    skipped: list[SkippedProblem] = field(default_factory=list)
    notes: list[ImportIssue] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        kinds: dict[str, int] = {}
        for problem in self.imported:
            for change in problem.changes:
                kinds[change.what] = kinds.get(change.what, 0) + 1
        return {
            "format": 1,
            "imported": len(self.imported),
            "skipped": len(self.skipped),
            "changes_by_kind": dict(sorted(kinds.items())),
            "size_estimates": [{"id": p.id, **e.to_dict()} for p in self.imported for e in p.sizes],
            "problems": [p.to_dict() for p in self.imported],
            "skipped_problems": [s.to_dict() for s in self.skipped],
            "notes": [asdict(n) for n in self.notes],
        }

    def dumps(self) -> str:
        return json.dumps(self.to_dict(), indent=2, ensure_ascii=False) + "\n"

    def render(self, details: bool = True) -> str:
        """The printed summary: one block per imported problem with its changes, then the skipped."""
        out: list[str] = []
        for problem in self.imported:
            status = f"Fast Downward: {problem.planner_status}" + (
                f", {problem.plan_length} steps" if problem.plan_length is not None else "")
            out.append(f"{problem.source} -> {problem.id} ({len(problem.changes)} changes; {status})")
            if details:
                out.extend(f"    {change.render()}" for change in problem.changes)
            for failure in problem.recorded_failures:
                out.append(f"    recorded failure {failure.file} <- {failure.source}: lacks {', '.join(failure.lacks) or 'nothing'}; "
                           f"adds {', '.join(failure.adds) or 'nothing'}")
            out.extend(f"    warning: {w.render()}" for w in problem.warnings)
        for skipped in self.skipped:
            out.append(f"{skipped.source}: skipped")
            out.extend(f"    {issue.render()}" for issue in skipped.issues)
        for note in self.notes:
            out.append(f"note: {note.render()}")
        out.extend(self._sizes())
        out.append(f"; imported {len(self.imported)} problems, skipped {len(self.skipped)}")
        return "\n".join(out)

    def _sizes(self) -> list[str]:
        """The size estimates, one line each, and the plates' and bowls' measured diameters."""
        rows = [(p, e) for p in self.imported for e in p.sizes]
        if not rows:
            return []
        out = ["sizes from the authors' boxes (camera fitted to the fixed objects; applied unless said):"]
        out.extend(f"    {p.id}: {e.render()}" for p, e in rows)
        measured: dict[str, list[float]] = {}
        for p in self.imported:
            for name, diameter in (p.camera.diameters.items() if p.camera else ()):
                measured.setdefault(name, []).append(diameter)
        for name, values in sorted(measured.items()):
            out.append(f"    {name} (not applied: the kitchen's size stays): {len(values)} photos, diameter "
                       f"{min(values):.3f} to {max(values):.3f} m, median {sorted(values)[len(values) // 2]:.3f} m")
        return out
