"""Recording a sweep's finished episodes: the driver's side of every backend.

Whichever backend ran an episode (the local pool in `runner`, Ray tasks in `ray_backend`), its
answer comes here, to the one `EpisodeRecorder` of the sweep: the record file first
(episodes/<key>.json, with its trajectories and execution records beside it), then the episode's
line in results.jsonl, which marks it done. Both backends import this module; neither imports
the other for it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from vilain_tamp.evaluation.execution_sweep import EXECUTIONS_SUFFIX
from vilain_tamp.evaluation.grid import EpisodeJob
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.progress import SweepProgress
from vilain_tamp.evaluation.result_line import ResultLine
from vilain_tamp.evaluation.results_file import ResultsAppender, SkippedLine

if TYPE_CHECKING:
    from vilain_tamp.evaluation.worker import JobOutcome

EPISODES_DIR = "episodes"
MAX_ERROR_CHARS = 300  # a worker's failure is kept to one line of this length at most


@dataclass
class SweepOutcome:
    """What a run of the sweep did."""

    planned: int  # episodes in the grid
    already_done: int  # found in results.jsonl (resume)
    recorded: int = 0  # finished and appended by this run
    failed: list[tuple[EpisodeKey, str]] = field(default_factory=list)  # could not run; not recorded
    wall_s: float = 0.0
    moved_aside: list[SkippedLine] = field(default_factory=list)  # unreadable lines moved to results.jsonl.torn
    ran_on: str = ""  # where the episodes ran, for the closing line ("with 2 workers", "on Ray ...")
    environment_note: str | None = None  # a resume added an environment to the sweep's (environment.json)


def worker_failure(error: BaseException) -> str:
    """One line saying why a worker process gave no answer."""
    text = " ".join(str(error).split()) or "no detail"
    if len(text) > MAX_ERROR_CHARS:
        text = text[: MAX_ERROR_CHARS - 3] + "..."
    return f"worker process failed: {type(error).__name__}: {text}"


def _write_json(path: Path, data: dict, indent: int | None = 2) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(data, indent=indent, ensure_ascii=False) + "\n", encoding="utf-8")
    tmp.replace(path)


@dataclass
class EpisodeRecorder:
    """The driver's side of every backend: records each finished episode once, as it comes in."""

    out: Path
    appender: ResultsAppender
    outcome: SweepOutcome
    bar: SweepProgress

    def finished(self, job: EpisodeJob, result: "JobOutcome | BaseException") -> None:
        """Record one finished episode: its record file first, then its line (the line marks it done).
        An exception (the worker process died) or an outcome without a record is a failure, not recorded."""
        out, outcome, bar = self.out, self.outcome, self.bar
        if isinstance(result, BaseException):
            outcome.failed.append((job.key, worker_failure(result)))
            bar.advance(False, recorded=False)
            return
        if result.record is None:
            outcome.failed.append((job.key, result.error or "no record"))
            bar.advance(False, recorded=False)
            return
        relative = f"{EPISODES_DIR}/{job.key.slug()}.json"
        record = dict(result.record)
        if result.solution is not None:
            from vilain_tamp.pipeline.solution import sidecar_name

            record["trajectories_file"] = sidecar_name(relative)
            _write_json(out / EPISODES_DIR / record["trajectories_file"], result.solution, indent=None)
        execution: dict[str, Any] | None = None
        if job.execution is not None:
            execution = {**job.execution.requested(), "runs": result.executions or [], "records": None}
            if result.execution_records:
                execution["records"] = f"{EPISODES_DIR}/{job.key.slug()}{EXECUTIONS_SUFFIX}"
                _write_json(out / execution["records"], {"executions": result.execution_records}, indent=None)
        _write_json(out / relative, record)
        line = ResultLine.from_record(job.key, record, job.paraphrase, relative, execution, job.label)
        self.appender.append(line)
        outcome.recorded += 1
        bar.advance(line.success)
