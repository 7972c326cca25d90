"""The key of one episode of a sweep: what makes it distinct from every other episode.

results.jsonl, the episode files and `--resume` all name episodes by this key, and the summary
orders by it, so results never depend on the order in which workers finished.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import asdict, dataclass, fields
from typing import Any

from vilain_tamp.benchmark.dataset import ALL_TASKS


@dataclass(frozen=True)
class EpisodeKey:
    """Task, problem, method, interpreter, N_CP,max, ICL examples, sample index and model name.

    `model` is the model a model-driven method asked ("" for the rules interpreter, and in lines
    written before model studies existed), so one sweep can compare several models. `start` is the
    problem corrective planning started from: 0 the interpreter's own (ViLaIn-INITIAL), k the
    problem's k-th recorded failure (`eval --from-recorded-failures`; 0 in older lines).
    """

    task: str
    problem: int
    method: str
    interpreter: str
    max_cp: int
    icl: int
    sample: int
    model: str = ""
    start: int = 0

    def slug(self) -> str:
        """A file name for the episode record (unique per key, readable)."""
        base = (f"{self.task}-{self.problem:02d}-{self.method}-{self.interpreter}"
                f"-cp{self.max_cp}-icl{self.icl}-s{self.sample}")
        return base + (f"-m{model_slug(self.model)}" if self.model else "") + (f"-f{self.start}" if self.start else "")

    def sort_key(self) -> tuple:
        """Benchmark task order first, then the numeric and named fields."""
        return (task_rank(self.task), self.task, self.problem, self.method, self.interpreter, self.model,
                self.max_cp, self.icl, self.sample, self.start)

    def setting(self) -> tuple[str, str, int, int]:
        """What a summary row groups by besides the task: method, interpreter, max_cp, icl."""
        return (self.method, self.interpreter, self.max_cp, self.icl)

    def to_dict(self) -> dict[str, Any]:
        """The key fields of a results line; `model` only when a model was asked, `start` only from a
        recorded failure (older lines have neither)."""
        data = asdict(self)
        if not self.model:
            del data["model"]
        if not self.start:
            del data["start"]
        return data

    @staticmethod
    def from_dict(data: dict[str, Any]) -> "EpisodeKey":
        """Read the key fields of a results line; ValueError names the first bad field."""
        values: dict[str, Any] = {}
        for f in fields(EpisodeKey):
            if f.name == "model":
                model = data.get("model", "")
                if not isinstance(model, str):
                    raise ValueError(f"key field 'model' must be a string, got {model!r}")
                values["model"] = model
                continue
            if f.name == "start":
                start = data.get("start", 0)
                if isinstance(start, bool) or not isinstance(start, int) or start < 0:
                    raise ValueError(f"key field 'start' must be a non-negative integer, got {start!r}")
                values["start"] = start
                continue
            if f.name not in data:
                raise ValueError(f"missing key field '{f.name}'")
            value = data[f.name]
            wanted = int if f.type in ("int", int) else str
            if wanted is int and (isinstance(value, bool) or not isinstance(value, int) or value < 0):
                raise ValueError(f"key field '{f.name}' must be a non-negative integer, got {value!r}")
            if wanted is str and (not isinstance(value, str) or not value):
                raise ValueError(f"key field '{f.name}' must be a non-empty string, got {value!r}")
            values[f.name] = value
        return EpisodeKey(**values)


KEY_FIELDS = tuple(f.name for f in fields(EpisodeKey))


def model_slug(model: str) -> str:
    """A model name as a file-name part: readable, and still unique when characters had to go."""
    safe = re.sub(r"[^A-Za-z0-9._-]+", "_", model)[:60]
    if safe == model:
        return safe
    return f"{safe}_{hashlib.sha256(model.encode('utf-8')).hexdigest()[:8]}"


def task_rank(task: str) -> int:
    """Position of a task in the benchmark (unknown tasks, e.g. from newer data, sort last)."""
    return ALL_TASKS.index(task) if task in ALL_TASKS else len(ALL_TASKS)
