"""`vilain-tamp render`: the scene observation (camera image and ground-truth boxes) of a scene file.

Renders the scene's initial state (arms at home, items where the file puts them) from the fixed
front camera. Exit codes: 0 written, 2 bad arguments or a malformed scene (one line naming the
field), 3 when no offscreen OpenGL library can be loaded (the line says what to install).
"""

from __future__ import annotations

import argparse
import re
import sys

from vilain_tamp import api
from vilain_tamp.cli.arguments import path_text
from vilain_tamp.errors import InputError


def _size(value: str) -> tuple[int, int]:
    match = re.fullmatch(r"\s*(\d{1,5})\s*[xX]\s*(\d{1,5})\s*", value)
    if not match:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT such as 1280x720, got '{value}'")
    width, height = int(match.group(1)), int(match.group(2))
    if not (16 <= width <= 4096 and 16 <= height <= 4096):
        raise argparse.ArgumentTypeError(f"expected a size between 16x16 and 4096x4096, got '{value}'")
    return width, height


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `render` subcommand."""
    parser = subparsers.add_parser(
        "render",
        help="render the camera observation of a scene",
        description="Render a scene (a scene JSON file or the name of a shipped example scene) from the "
        "fixed front camera: PNG image, optionally the ground-truth boxes as JSON "
        "[[label, [xmin, ymin, xmax, ymax]], ...] normalised to [0, 1].",
    )
    parser.add_argument("scene", metavar="SCENE", type=path_text,
                        help="scene file, or an example scene name (see --list)", nargs="?")
    parser.add_argument("--out", metavar="PNG", type=path_text, help="where to write the image")
    parser.add_argument("--boxes", metavar="JSON", type=path_text, help="also write the visible objects' boxes here")
    parser.add_argument("--annotate", action="store_true", help="draw the boxes and labels onto the image")
    parser.add_argument("--size", metavar="WxH", type=_size, default=(1280, 720), help="image size (default 1280x720)")
    parser.add_argument("--list", action="store_true", help="list the shipped example scenes and exit")
    parser.set_defaults(func=run_render)


def run_render(args: argparse.Namespace) -> int:
    """Read the flags, render and write through the API, say what was written."""
    if args.list:
        for name in api.list_scenes():
            print(name)
        return 0
    if not args.scene:
        raise InputError("missing SCENE (a scene file or one of: " + ", ".join(api.list_scenes()) + ")")
    if args.out is None:
        raise InputError("missing --out PNG")
    try:
        written = api.render_to_files(args.scene, args.out, boxes=args.boxes, size=args.size, annotate=args.annotate)
    except api.RenderingUnavailable as error:
        print(f"vilain-tamp render: error: {error}", file=sys.stderr)
        return 3
    print(f"wrote {written.image} ({written.size[0]}x{written.size[1]}, {written.box_count} boxes)")
    if written.boxes is not None:
        print(f"wrote {written.boxes}")
    return 0
