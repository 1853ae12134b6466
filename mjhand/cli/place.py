"""``mjhand place``: place the four fingers of a hand of a given size."""

from __future__ import annotations

import argparse
import json
import sys

from mjhand.cli.common import EXIT_OK
from mjhand.cli.parsers import json_option, out_option, parent, size_options
from mjhand.cli.values import InputPath


def add_parser(commands) -> None:
    """Add ``place`` to the subcommands ``commands``."""
    links = parent()
    links.add_argument(
        "--links",
        type=InputPath("a TOML table of link lengths and widths"),
        help="TOML table of link lengths and widths",
    )
    place = commands.add_parser(
        "place",
        help="place the four fingers of a hand of a given size",
        description="Link lengths, finger bases and inclinations from a hand length and "
        "breadth (docs/design.md, 'Finger placement'); prints them beside the paper's table "
        "and, with --out, writes a spec TOML the rest of mjhand reads.",
        parents=[
            size_options("wrist to tip", "across MCPs", required=True),
            links,
            out_option("spec TOML to write (default: none is written)", (".toml",)),
            json_option("print the placement as JSON"),
        ],
    )
    place.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Place the fingers; print the table (or JSON) and write the spec."""
    from mjhand.placement import place_fingers, placement_table, write_placement

    placement = place_fingers(args.length, args.breadth, links=args.links)
    if args.json:
        print(json.dumps(placement.as_dict(), indent=2))
    else:
        print(placement_table(placement))
    where = sys.stderr if args.json else sys.stdout
    if args.out is not None:
        write_placement(placement, args.out)
        print(f"spec written to {args.out}", file=where)
    else:
        print("no spec written: give --out FILE.toml to write one", file=where)
    return EXIT_OK
