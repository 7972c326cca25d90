"""`vilain-tamp render`: the scene observation (camera image and ground-truth boxes) of a scene file.

Renders the scene's initial state (arms at home, items where the file puts them) from the fixed
front camera. Exit codes: 0 written, 2 bad arguments or a malformed scene (one line naming the
field), 3 when no offscreen OpenGL library can be loaded (the line says what to install).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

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
    """Load, build, render, write."""
    import vilain_tamp.world  # noqa: F401 - sets MUJOCO_GL before MuJoCo loads
    from vilain_tamp.world.scene.examples import list_example_scenes, resolve_scene

    if args.list:
        for name in list_example_scenes():
            print(name)
        return 0
    if not args.scene:
        raise InputError("missing SCENE (a scene file or one of: " + ", ".join(list_example_scenes()) + ")")
    if args.out is None:
        raise InputError("missing --out PNG")
    args.out = Path(args.out)
    args.boxes = Path(args.boxes) if args.boxes is not None else None
    for path in (args.out, args.boxes):
        if path is not None and path.is_dir():
            raise InputError(f"{path}: is a directory, not a file name")
        if path is not None and path.parent != Path("") and not path.parent.is_dir():
            raise InputError(f"{path}: the folder {path.parent} does not exist")
    scene = resolve_scene(args.scene)

    from vilain_tamp.world.camera import RenderingUnavailable, render, save_boxes, save_png
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.state import initial_state

    model = build_model(scene)
    try:
        frame = render(model, initial_state(model), size=args.size, annotate=args.annotate)
    except RenderingUnavailable as error:
        print(f"vilain-tamp render: error: {error}", file=sys.stderr)
        return 3
    try:
        save_png(frame.rgb, args.out)
        if args.boxes is not None:
            save_boxes(frame.boxes, args.boxes)
    except OSError as error:
        raise InputError(f"cannot write output: {error}") from None
    print(f"wrote {args.out} ({frame.size[0]}x{frame.size[1]}, {len(frame.boxes)} boxes)")
    if args.boxes is not None:
        print(f"wrote {args.boxes}")
    return 0
