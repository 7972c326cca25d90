"""Executing a verified plan in physics from Python, as `vilain-tamp execute` does."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.execution.disturb import Disturbances
    from vilain_tamp.execution.records import ExecutionRecord
    from vilain_tamp.pipeline.episode import EpisodeRecord

__all__ = ["execute", "read_disturbances", "read_episode_record"]


def execute(
    episode: "EpisodeRecord | str | Path",
    *,
    disturb: str | None = None,
    adaptive: bool = True,
    seed: int = 0,
    video: str | Path | None = None,
) -> "ExecutionRecord":
    """Execute an episode's verified plan in MuJoCo physics (paper Section V-D).

    `episode`: an `EpisodeRecord` (from `run_episode`, which keeps its trajectories in memory), or
    an episode directory / `episode.json` written by `run --out` (its `trajectories.json` is run as
    stored). `disturb` is `--disturb`'s text (e.g. "slice-displacement=0.04"); `adaptive=False`
    executes open loop; `video` writes an MP4 or GIF from the scene camera. Returns the
    `ExecutionRecord`: `success` (every goal literal holds on the physical end state), the goal's
    judgements, replans, failures (with their three-level `feedback`), times.
    """
    from vilain_tamp.execution.disturb import parse_disturbances
    from vilain_tamp.pipeline.episode import EpisodeRecord
    from vilain_tamp.pipeline.execute_episode import PlanNotRealised, execute_episode

    parse_disturbances(disturb)  # refused before anything runs
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed: expected a non-negative integer, got {seed!r}")
    record_path = None
    if isinstance(episode, EpisodeRecord):
        record = episode
    else:
        record, record_path = read_episode_record(episode)
    try:
        return execute_episode(record, disturb=disturb, adaptive=adaptive, seed=seed,
                               video=str(video) if video is not None else None, record_path=record_path)
    except PlanNotRealised as why:
        raise InputError(str(why)) from None


def read_episode_record(episode: str | Path) -> tuple["EpisodeRecord", Path]:
    """The record of an episode directory (its `episode.json`, from `run --out`) or a record
    file, and where it was; no record there, or one that does not read, is an `InputError`."""
    from vilain_tamp.pipeline.episode import EpisodeRecord

    path = Path(episode)
    path = path / "episode.json" if path.is_dir() else path
    if not path.is_file():
        raise InputError(f"no episode record at {path}")
    try:
        return EpisodeRecord.read(path), path
    except (ValueError, TypeError, KeyError) as error:
        raise InputError(f"{path}: not an episode record ({error})") from None


def read_disturbances(text: str | None) -> "Disturbances":
    """`--disturb`'s `KIND=VALUE,...` (or none) as seeded disturbances; a bad part is an
    `InputError` naming it, so that bad input is refused before anything is planned."""
    from vilain_tamp.execution.disturb import parse_disturbances

    return parse_disturbances(text)
