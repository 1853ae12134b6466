"""``mjhand compare``: the same tests on several hands, side by side."""

from __future__ import annotations

import argparse
from pathlib import Path

from mjhand.cli.common import EXIT_OK, kapandji_settings
from mjhand.cli.parsers import hands_option, ik_options, json_option, out_option


def add_parser(commands) -> None:
    """Add ``compare`` to the subcommands ``commands``."""
    compare = commands.add_parser(
        "compare",
        help="the same tests on several hands, side by side",
        description="The 16-target Kapandji test, the clinical score, TOI, sigma_r, the "
        "per-finger volumes and the hand's length and breadth of each hand; writes "
        "DIR/compare.md, DIR/compare.json and DIR/<hand>/contact_sheet.png.",
        parents=[
            hands_option(),
            out_option("output folder", default=Path("compare")),
            ik_options(),
            json_option("print compare.json"),
        ],
    )
    compare.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Compare the hands; print the table (or compare.json)."""
    from mjhand.hand.compare import compare_hands, markdown

    figures = compare_hands(args.hand, args.out, settings=kapandji_settings(args))
    if args.json:
        print((args.out / "compare.json").read_text(encoding="utf-8"), end="")
    else:
        print(markdown(figures), end="")
        print(f"wrote {args.out}/compare.md, compare.json and a contact sheet per hand")
    return EXIT_OK
