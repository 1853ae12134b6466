"""``mjhand toi``: the Thumb Opposability Index of a thumb base."""

from __future__ import annotations

import argparse
import json

from mjhand.cli.common import EXIT_OK, hand_spec_from_flags
from mjhand.cli.parsers import json_option, parent, sources, thumb_base_option
from mjhand.cli.values import Number
from mjhand.errors import MjhandError


def add_parser(commands) -> None:
    """Add ``toi`` to the subcommands ``commands``."""
    grid = parent()
    grid.add_argument(
        "--cell", type=Number(0.25, 10.0, "mm"), default=2.0, help="grid cell edge [mm]"
    )
    toi = commands.add_parser(
        "toi",
        help="the Thumb Opposability Index of a thumb base",
        description="Volumes the thumb tip shares with each finger's MCP, PIP, DIP and tip over "
        "their joint spaces; TOI and the relative standard deviation across the fingers.",
        parents=[
            sources("spec", "hand"),
            thumb_base_option("thumb base position [mm] and orientation about z [deg]"),
            grid,
            json_option(),
        ],
    )
    toi.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Measure the TOI; print it with the volumes per finger (or JSON)."""
    from mjhand.metrics.opposability import thumb_opposability
    from mjhand.model.geometry import hand_geometry

    if args.hand is not None:
        from mjhand.hand import prepared
        from mjhand.metrics.opposability import model_opposability

        if args.thumb_base is not None:
            raise MjhandError("--thumb-base: accepted only with --spec (a model fixes its base)")
        result = model_opposability(prepared(args.hand).model, cell_mm=args.cell)
    else:
        spec = hand_spec_from_flags(args.spec, args.thumb_base)
        result = thumb_opposability(hand_geometry(spec), cell_mm=args.cell)
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
        return EXIT_OK
    print(
        f"TOI {result.toi:.4f} (thumb length {result.thumb_length_mm:.1f} mm, "
        f"{result.cell_mm:g} mm cells); relative standard deviation "
        f"{result.rsd_percent:.1f} %"
    )
    for finger, volumes in result.volumes_mm3.items():
        parts = ", ".join(f"{p} {v:.0f}" for p, v in volumes.items())
        print(f"  {finger:7s} {result.per_finger_mm3[finger]:8.0f} mm^3  ({parts})")
    return EXIT_OK
