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
from typing import TYPE_CHECKING

from vilain_tamp import api
from vilain_tamp.cli.arguments import input_file, output_file, path_text

if TYPE_CHECKING:  # pragma: no cover - names for annotations only
    from vilain_tamp.pipeline.episode import EpisodeRecord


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
    path = api.write_episode_page(episode_dir, out, video=video, pictures=pictures)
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


def write_run_key_frames(out: str | Path, record: EpisodeRecord, quiet: bool = False) -> list[Path]:
    """`run --out`: one PNG per action of the verified plan in OUT/keyframes/ (none without one)."""
    frames = api.write_episode_key_frames(out, record)
    if frames.unavailable is not None:
        _say(f"note: no key frames ({frames.unavailable})", quiet)
    elif frames.written:
        _say(f"wrote {len(frames.written)} key frames to {frames.folder}", quiet)
    return list(frames.written)


def write_tamp_pictures(out: str | Path, result: api.SolveResult, quiet: bool = False) -> list[Path]:
    """`tamp --out`: snapshots of the failures (PNG and snapshots.json, drawn from the moments
    the feedback stores), or the key frames of a verified plan."""
    pictures = api.write_solve_pictures(out, result)
    if pictures.unavailable is not None:
        _say(f"note: no pictures ({pictures.unavailable})", quiet)
        return []
    if isinstance(pictures, api.KeyFrames):
        _say(f"wrote {len(pictures.written)} key frames to {pictures.folder}", quiet)
        return list(pictures.written)
    if pictures.note:
        _say(f"note: {pictures.note}", quiet)
    if not pictures.found:
        _say("no failure with a geometric cause to picture", quiet)
        return []
    written = pictures.written
    _say(f"wrote {len(written)} failure snapshot{'s' if len(written) != 1 else ''} to {out}: "
         + ", ".join(p.name for p in written), quiet)
    return list(written)
