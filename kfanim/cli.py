"""The command line, ``kfanim render``.

    kfanim render OUT.gif [--animation FILE] [--mesh FILE] [--fps N] [--size WxH]

Renders an animation off-screen to a GIF or MP4 (by the suffix of OUT) with a progress bar on
stderr; with no options it renders the bundled default animation on the bundled airplane.
Exit codes: 0 done, 1 a file could not be read or written (the message names it),
2 bad command-line arguments.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

__all__ = ["main", "build_parser", "TextProgress"]


def _size(text: str) -> tuple[int, int]:
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT such as 640x480; got {text!r}")
    width, height = (int(p) for p in parts)
    if not (16 <= width <= 4096 and 16 <= height <= 4096):
        raise argparse.ArgumentTypeError(
            f"width and height must lie between 16 and 4096 pixels; got {text!r}"
        )
    return width, height


def _fps(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number; got {text!r}") from None
    if not (0 < value <= 240):
        raise argparse.ArgumentTypeError(f"must lie in (0, 240] frames per second; got {text!r}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="kfanim", description="kfanim: key-frame animation.")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    render = commands.add_parser(
        "render",
        help="render an animation to a GIF or MP4 file",
        description="Render an animation on a mesh off-screen to OUT (.gif or .mp4). Without "
        "options: the bundled default animation on the bundled airplane.",
    )
    render.add_argument("out", metavar="OUT", help="output file, .gif or .mp4")
    render.add_argument("--animation", metavar="FILE", help="animation JSON (kfanim-animation)")
    render.add_argument("--mesh", metavar="FILE", help="mesh file: .obj, .ply or .stl")
    render.add_argument(
        "--fps", type=_fps, metavar="N", help="frames per second (default: the animation's)"
    )
    render.add_argument(
        "--size",
        type=_size,
        default=(640, 480),
        metavar="WxH",
        help="picture size in pixels (default 640x480)",
    )
    return parser


class TextProgress:
    """A one-line text progress bar: ``[#########.........]  12/48 frames``."""

    def __init__(self, stream=None, width: int = 30, label: str = "frames") -> None:
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self.label = label

    def __call__(self, done: int, total: int) -> None:
        filled = int(round(self.width * done / max(total, 1)))
        bar = "#" * filled + "." * (self.width - filled)
        end = "\n" if done >= total else ""
        self.stream.write(f"\r[{bar}] {done:>{len(str(total))}}/{total} {self.label}{end}")
        self.stream.flush()


def _render(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    from pathlib import Path

    from .keyframes import default_animation, load_animation
    from .mesh import default_mesh, load_mesh
    from .render import FORMATS

    out = Path(args.out)
    if out.suffix.lower() not in FORMATS:
        choices = " or ".join(FORMATS)
        parser.error(f"OUT must end in {choices}; got {args.out!r}")
    try:
        animation = (
            default_animation() if args.animation is None else load_animation(args.animation)
        )
        mesh = default_mesh() if args.mesh is None else load_mesh(args.mesh)
    except (ValueError, OSError) as exc:  # KeyframeError is a ValueError; messages name the file
        print(f"kfanim render: error: {exc}", file=sys.stderr)
        return 1
    from .render import render_animation

    fps = animation.fps if args.fps is None else args.fps
    try:
        render_animation(animation, mesh, out, fps=fps, size=args.size, progress=TextProgress())
    except (ValueError, OSError) as exc:
        print(f"kfanim render: error: cannot write {args.out}: {exc}", file=sys.stderr)
        return 1
    width, height = args.size
    print(f"wrote {args.out} ({animation.duration:g} s at {fps:g} fps, {width}x{height})")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 done, 1 file problem, 2 bad arguments)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command == "render":
            return _render(args, parser)
    except SystemExit as exc:  # argparse reports bad arguments (code 2) and --help (code 0)
        return int(exc.code or 0)
    return 2  # pragma: no cover - argparse requires a command


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
