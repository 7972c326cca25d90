"""`vilain-tamp report EPISODE`: the episode page, one self-contained HTML file.

    vilain-tamp report runs/ss6                  # writes runs/ss6/index.html
    vilain-tamp report runs/ss6 --out ss6.html --video runs/ss6.mp4
    vilain-tamp report runs/rules/episodes/KEY.json   # an eval's record: writes episodes/KEY.html

The page shows the instruction and the observation with boxes, every attempt (the problem and
what changed, the plan, the failure tree, the trace, the message and snapshots of the failure),
the final plan as an animation with a scrubber, and the times and model usage. It also holds
the helpers `run --out` (key frames, `--report`) and `tamp --out` (snapshots, key frames) use.
Exit codes: 0 written, 2 bad input (no episode there), 3 no offscreen rendering at all.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from vilain_tamp.cli.arguments import input_file, output_file, path_text
from vilain_tamp.errors import InputError
from vilain_tamp.world.gl import RenderingUnavailable


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "report", help="write the episode page (HTML) of a stored episode",
        description="Write one self-contained HTML page about an episode directory written by `run --out`: the "
        "instruction and observation, each attempt's problem diff, plan, failure tree, trace, message and failure "
        "snapshots, the final plan as an animation, and times and model usage. Images are embedded; nothing is "
        "fetched from the network. Exit 0 when written, 2 on bad input.")
    parser.add_argument("episode", metavar="EPISODE", type=path_text,
                        help="a directory holding episode.json (from `run --out`), or a record file (an eval's "
                             "episodes/KEY.json)")
    parser.add_argument("--out", metavar="FILE", type=output_file,
                        help="where to write (default: index.html beside episode.json, KEY.html beside KEY.json)")
    parser.add_argument("--video", metavar="FILE", type=input_file,
                        help="an execution video (MP4 or GIF) to show beside the animation (linked, not embedded)")
    parser.add_argument("--no-pictures", action="store_true",
                        help="no rendering: leave out the observation, the snapshots and the animation")
    parser.set_defaults(func=run)


def _say(text: str, quiet: bool) -> None:
    print(text, file=sys.stderr if quiet else sys.stdout)


def _size(path: Path) -> str:
    size = path.stat().st_size
    return f"{size / 1e6:.1f} MB" if size >= 1e6 else f"{size / 1e3:.0f} kB"


def write_report(episode_dir: str | Path, out: str | None = None, video: str | None = None, pictures: bool = True,
                 quiet: bool = False) -> Path:
    """Write the episode page and say where; a directory without episode.json is bad input."""
    from vilain_tamp.pages.episode_page import record_file, write_episode_page

    record_path = record_file(episode_dir)
    if not record_path.is_file():
        where = f"{episode_dir}: no episode.json here" if Path(episode_dir).is_dir() else f"{episode_dir}: no such record"
        raise InputError(f"{where} (write one with `vilain-tamp run --out DIR`)")
    try:
        path = write_episode_page(record_path, out, video=video, pictures=pictures)
    except (ValueError, KeyError, TypeError) as error:  # a record or trajectories file that does not read
        raise InputError(f"{record_path}: cannot make its page: {error}") from None
    _say(f"wrote {path} ({_size(path)})", quiet)
    return path


def run(args: argparse.Namespace) -> int:
    write_report(args.episode, args.out, args.video, pictures=not args.no_pictures)
    return 0


def executed_video(video: str | None) -> str | None:
    """The video `run --execute --video FILE` wrote (a GIF beside it without ffmpeg), if any."""
    if not video:
        return None
    for path in (Path(video), Path(video).with_suffix(".gif")):
        if path.is_file():
            return str(path)
    return None


def write_run_key_frames(out: str | Path, record: Any, quiet: bool = False) -> list[Path]:
    """`run --out`: one PNG per action of the verified plan in OUT/keyframes/ (none without one)."""
    from vilain_tamp.pages.frames import key_frames, write_key_frames
    from vilain_tamp.pipeline.solution import load_solution
    from vilain_tamp.world.scene.reader import parse as parse_scene

    if not record.plan_found or not record.scene or not record.trajectories_file:
        return []
    try:
        solution = load_solution(Path(out) / "episode.json", record.trajectories_file)
        if solution is None:
            return []
        frames = key_frames(parse_scene(record.scene, "the episode's scene"), solution.plan, solution.segments)
    except RenderingUnavailable as error:
        _say(f"note: no key frames ({error})", quiet)
        return []
    written = write_key_frames(out, frames)
    if written:
        _say(f"wrote {len(written)} key frames to {written[0].parent}", quiet)
    return written


def write_tamp_pictures(out: str | Path, scene: Any, result: Any, quiet: bool = False) -> list[Path]:
    """`tamp --out`: snapshots of the failures (PNG and snapshots.json, drawn from the moments
    the feedback stores), or the key frames of a verified plan."""
    from vilain_tamp.pages.frames import key_frames, write_key_frames
    from vilain_tamp.pages.snapshots import failure_snapshots, write_snapshots

    Path(out).mkdir(parents=True, exist_ok=True)
    try:
        if result.success:
            written = write_key_frames(out, key_frames(scene, result.plan, result.trajectories))
            _say(f"wrote {len(written)} key frames to {Path(out) / 'keyframes'}", quiet)
            return written
        found = failure_snapshots(scene, result.feedback)
    except RenderingUnavailable as error:
        _say(f"note: no pictures ({error})", quiet)
        return []
    if found.note:
        _say(f"note: {found.note}", quiet)
    if not found.items:
        _say("no failure with a geometric cause to picture", quiet)
        return []
    written = write_snapshots(out, found.items)
    _say(f"wrote {len(written)} failure snapshot{'s' if len(written) != 1 else ''} to {out}: "
         + ", ".join(p.name for p in written), quiet)
    return written
