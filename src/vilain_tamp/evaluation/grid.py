"""The sweep as a list of episode jobs: tasks × problems × methods × N_CP,max × ICL × samples.

Sample k of a problem runs with seed S+k; with the rules interpreter it also reads the k-th
wording of the instruction (the instruction itself, then paraphrase 1, 2, ... cyclically), so
repeated samples of a deterministic interpreter still measure something. A model interpreter
keeps the instruction; sample k is an independent model answer: its requests carry seed S+k and
the sample index, which key the cache and the cassettes, so a rerun gets each sample back exactly
(with the default temperature 0 the answers only differ as far as the server's seed makes them).
Each model studied (`--models`, `[[models]]`) is its own setting, named in the episode key.
A sweep from recorded failures (`--from-recorded-failures`) runs, instead of each problem once from
the interpreter's own problem, each problem that has recorded wrong interpretations once from each
of them (the key's `start`), and leaves out the problems that have none.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

from vilain_tamp.benchmark.dataset import BenchmarkProblem, list_problems, load_problem
from vilain_tamp.contract.budgets import MAX_QUERIES, WALL_CLOCK_LIMIT_S
from vilain_tamp.errors import InputError
from vilain_tamp.evaluation.execution_sweep import ExecutionSweep
from vilain_tamp.evaluation.keys import EpisodeKey
from vilain_tamp.evaluation.model_study import model_of
from vilain_tamp.pipeline.icl import ICL_SOURCES
from vilain_tamp.pipeline.methods import MethodSettings


@dataclass(frozen=True)
class SweepGrid:
    """The axes of a sweep. `settings` holds one runnable MethodSettings per (method, interpreter)."""

    tasks: tuple[str, ...]
    settings: tuple[MethodSettings, ...]
    max_cps: tuple[int, ...]
    icls: tuple[int, ...]
    samples: int = 1
    seed: int = 0
    limit: int | None = None  # only the first N problems of each task (tests, quick looks)
    problems: tuple[int, ...] | None = None  # only these problem numbers of each task (tests)
    motion_time_s: float = WALL_CLOCK_LIMIT_S  # the outer safety limit of each motion search
    motion_queries: int = MAX_QUERIES  # the counted budget that decides it
    benchmark: str | None = None  # a benchmark directory other than the packaged one (e.g. an import)
    execution: ExecutionSweep | None = None  # --execute: the executions after each verified plan
    from_recorded_failures: bool = False  # start from each recorded failure of a problem, not from INITIAL


@dataclass(frozen=True)
class EpisodeJob:
    """Everything a worker process needs to run one episode (small and picklable)."""

    key: EpisodeKey
    seed: int
    instruction: str
    paraphrase: int  # 0 = the problem's instruction, k = its k-th paraphrase
    settings: MethodSettings
    motion_time_s: float
    benchmark: str | None = None  # where the problem's files are (None: the packaged benchmark)
    execution: ExecutionSweep | None = None  # executions after a verified plan (None: planning only)
    label: str = ""  # the problem's label (feasible, needs_correction, infeasible), kept in its result line
    motion_queries: int = MAX_QUERIES  # the motion search's counted budget (motion_time_s: its safety limit)


def wording(problem: BenchmarkProblem, sample: int) -> tuple[str, int]:
    """The instruction text of sample k and which wording it is (0 = the instruction)."""
    texts = (problem.instruction, *problem.paraphrases)
    index = sample % len(texts)
    return texts[index], index


def expand(grid: SweepGrid) -> list[EpisodeJob]:
    """Every episode of the grid, in key order."""
    jobs: list[EpisodeJob] = []
    models = [model_of(settings) for settings in grid.settings]
    for task in grid.tasks:
        problems = list_problems(task, grid.benchmark)
        if grid.problems is not None:
            numbers = {p.number for p in problems}
            for number in grid.problems:
                if number not in numbers:
                    known = ", ".join(str(n) for n in sorted(numbers)) or "none"
                    raise InputError(f"--problems: task '{task}' has no problem {number} (problems: {known})")
            problems = [p for p in problems if p.number in grid.problems]
        if grid.limit is not None:
            problems = problems[: grid.limit]
        for problem in problems:
            starts = range(1, len(problem.recorded_failures) + 1) if grid.from_recorded_failures else (0,)
            for settings, model, start in ((s, m, k) for s, m in zip(grid.settings, models) for k in starts):
                for max_cp in grid.max_cps:
                    for icl in grid.icls:
                        for sample in range(grid.samples):
                            if settings.interpreter == "rules":
                                text, index = wording(problem, sample)
                            else:
                                text, index = problem.instruction, 0
                            key = EpisodeKey(task, problem.number, settings.method, settings.interpreter,
                                             max_cp, icl, sample, model, start)
                            jobs.append(EpisodeJob(key, grid.seed + sample, text, index,
                                                   replace(settings, icl=icl, sample=sample), grid.motion_time_s,
                                                   grid.benchmark, grid.execution, problem.label,
                                                   grid.motion_queries))
    return sorted(jobs, key=lambda job: job.key.sort_key())


def refuse_unservable(jobs: Sequence[EpisodeJob]) -> None:
    """`InputError` before anything runs when a setting cannot be served for the problems swept
    (else every episode would end as an error line): a model asked to see the photo of problems
    that have none, or in-context examples from a task the benchmark swept does not hold."""
    without_photo = sorted({f"{job.key.task}/{job.key.problem:02d}" for job in jobs
                            if job.settings.observation == "photo" and job.settings.needs_model()
                            and load_problem(job.key.task, job.key.problem, job.benchmark).photo() is None})
    if without_photo:
        raise InputError(f"--observation photo: {len(without_photo)} problem(s) swept have no photo kept with them "
                         f"({', '.join(without_photo[:3])}{', ...' if len(without_photo) > 3 else ''}); only imported "
                         "problems of the authors' dataset do: use --observation render, or sweep those")
    for source, benchmark in sorted({(job.settings.icl_source, job.benchmark or "") for job in jobs
                                     if job.key.icl > 0 and job.settings.icl_source not in ICL_SOURCES}):
        if not list_problems(source, benchmark or None):
            raise InputError(f"--icl-source {source}: the benchmark swept has no {source} problems to take "
                             "in-context examples from")
