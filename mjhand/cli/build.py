"""``mjhand build``: generate the MJCF model folder of a hand."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mjhand.cli.common import EXIT_OK, hand_spec_from_flags
from mjhand.cli.parsers import json_option, out_option, spec_option


def add_parser(commands) -> None:
    """Add ``build`` to the subcommands ``commands``."""
    build = commands.add_parser(
        "build",
        help="generate the MJCF model folder of a hand",
        description="Write hand.xml, scene.xml, README.md (model card), spec.toml, hand.toml "
        "(its hand description) and hand.png.",
        parents=[
            spec_option(),
            out_option("output folder (default: models/<spec name>)"),
            json_option("print a JSON summary"),
        ],
    )
    build.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Write the model folder; print its summary."""
    from mjhand.build import build_model_dir
    from mjhand.units import g_from_kg

    spec = hand_spec_from_flags(args.spec)
    out = args.out if args.out is not None else Path("models") / spec.name
    out, summary = build_model_dir(spec, out)
    if args.json:
        print(json.dumps({**summary.as_dict(), "out": str(out)}, indent=2))
    else:
        print(
            f"{summary.name}: {summary.dofs} DoFs, {summary.joints} joints, "
            f"{summary.actuators} actuators, {g_from_kg(summary.mass_kg):.1f} g, "
            f"{summary.length_mm:.1f} mm long, {summary.breadth_mm:.1f} mm broad"
        )
        print(f"wrote {out}/hand.xml, scene.xml, README.md, spec.toml, hand.toml, hand.png")
    return EXIT_OK
