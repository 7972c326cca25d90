"""Pictures and pages of results, as `vilain-tamp report`, `tamp --out` and `run --out` write
them: the episode page, a verified plan's key frames, the snapshots of a failure. A machine
without offscreen rendering is said in the returned record, not raised, so that the result the
pictures are of still stands."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from vilain_tamp.errors import InputError

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.api.inputs import SolveResult
    from vilain_tamp.pipeline.episode import EpisodeRecord

__all__ = ["FailureSnapshots", "KeyFrames", "write_episode_key_frames", "write_episode_page", "write_solve_pictures"]


@dataclass(frozen=True)
class KeyFrames:
    """One PNG per action of a verified plan, in `folder`; `unavailable` says why none were
    rendered when the machine has no offscreen OpenGL (else None)."""

    folder: Path
    written: tuple[Path, ...]
    unavailable: str | None = None


@dataclass(frozen=True)
class FailureSnapshots:
    """Pictures of a failure's geometric causes (PNG and snapshots.json in `folder`): `found` how
    many the feedback's moments give, `note` what the drawing had to say, `unavailable` why none
    were rendered when the machine has no offscreen OpenGL."""

    folder: Path
    written: tuple[Path, ...]
    found: int
    note: str | None = None
    unavailable: str | None = None


def write_episode_page(episode: str | Path, out: str | Path | None = None, *, video: str | None = None,
                       pictures: bool = True) -> Path:
    """Write the self-contained HTML page of an episode directory (`run --out`) or record file
    (an eval's `episodes/KEY.json`); returns its path. No record there, or one that does not
    read, is an `InputError`."""
    from vilain_tamp.pages.episode_page import record_file, write_episode_page as write_page

    record_path = record_file(episode)
    if not record_path.is_file():
        where = f"{episode}: no episode.json here" if Path(episode).is_dir() else f"{episode}: no such record"
        raise InputError(f"{where} (write one with `vilain-tamp run --out DIR`)")
    try:
        return write_page(record_path, out, video=video, pictures=pictures)
    except (ValueError, KeyError, TypeError) as error:  # a record or trajectories file that does not read
        raise InputError(f"{record_path}: cannot make its page: {error}") from None


def write_solve_pictures(out: str | Path, result: SolveResult) -> KeyFrames | FailureSnapshots:
    """A `solve` result's pictures under `out`: the key frames of a verified plan, else the
    snapshots of the failure (drawn from the moments its feedback stores)."""
    from vilain_tamp.pages.frames import key_frames, write_key_frames
    from vilain_tamp.pages.snapshots import failure_snapshots, write_snapshots
    from vilain_tamp.world.gl import RenderingUnavailable

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        if result.success:
            frames = key_frames(result.scene, result.plan, result.trajectories)
            return KeyFrames(folder / "keyframes", tuple(write_key_frames(out, frames)))
        found = failure_snapshots(result.scene, result.feedback)
    except RenderingUnavailable as error:
        if result.success:
            return KeyFrames(folder / "keyframes", (), unavailable=str(error))
        return FailureSnapshots(folder, (), 0, unavailable=str(error))
    written = tuple(write_snapshots(out, found.items)) if found.items else ()
    return FailureSnapshots(folder, written, len(found.items), note=found.note or None)


def write_episode_key_frames(out: str | Path, record: EpisodeRecord) -> KeyFrames:
    """`run --out`: one PNG per action of the episode's verified plan in OUT/keyframes/, realised
    from the trajectories file beside `OUT/episode.json` (none without a verified plan)."""
    from vilain_tamp.pages.frames import key_frames, write_key_frames
    from vilain_tamp.pipeline.solution import load_solution
    from vilain_tamp.world.gl import RenderingUnavailable
    from vilain_tamp.world.scene.reader import parse as parse_scene

    folder = Path(out) / "keyframes"
    if not record.plan_found or not record.scene or not record.trajectories_file:
        return KeyFrames(folder, ())
    try:
        solution = load_solution(Path(out) / "episode.json", record.trajectories_file)
        if solution is None:
            return KeyFrames(folder, ())
        frames = key_frames(parse_scene(record.scene, "the episode's scene"), solution.plan, solution.segments)
    except RenderingUnavailable as error:
        return KeyFrames(folder, (), unavailable=str(error))
    return KeyFrames(folder, tuple(write_key_frames(out, frames)))
