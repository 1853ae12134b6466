"""``mjhand design``: the whole method on one hand, from placement to the report."""

from __future__ import annotations

import argparse
from pathlib import Path

from mjhand.cli.common import EXIT_FAILED, EXIT_OK, hand_spec_from_flags
from mjhand.cli.parsers import (
    fresh_option,
    out_option,
    parent,
    size_options,
    space_option,
    spec_option,
    workers_option,
)
from mjhand.cli.values import Number
from mjhand.errors import MjhandError


def add_parser(commands) -> None:
    """Add ``design`` to the subcommands ``commands``."""
    budget = parent()
    budget.add_argument(
        "--budget",
        type=Number(0, 100_000, integer=True),
        help="Kapandji verifications the search may spend, highest TOI first "
        "(default 60: mjhand.design.DEFAULT_BUDGET); raise it when the search stops "
        "with bases unverified",
    )
    budget.add_argument(
        "--patience",
        type=Number(0, 100_000, integer=True),
        help="stop the search after this many Kapandji verifications in a row fail with "
        "none passed (default 12: mjhand.design.DEFAULT_PATIENCE; 0: never)",
    )
    videos = parent()
    videos.add_argument(
        "--no-videos",
        action="store_true",
        help="skip the grasp and gesture-sequence videos (the images are kept)",
    )
    axes = parent()
    axes.add_argument(
        "--thumb-axes",
        type=Number(0, 100_000, integer=True),
        default=0,
        metavar="N",
        help="also score N thumb-axis sets at the chosen base (mjhand thumb-axes, one round; "
        "about 8 s of a core each; default 0: not run)",
    )
    design = commands.add_parser(
        "design",
        help="the whole method on one hand: search, model, checks, renders and a report",
        description="Place the fingers (with --length/--breadth), search the thumb base, "
        "build the model, run the Kapandji test, TOI, the gestures and the grasps, and write "
        "DIR/report/index.html and DIR/summary.json. With no arguments: the built-in child "
        "hand. Exit status 0 when every check passes, 1 when one fails.",
        parents=[
            spec_option("hand spec TOML"),
            size_options("hand length to place", "hand breadth to place"),
            space_option("search space TOML (default: scaled)"),
            out_option("output folder (default: design/<spec name>)"),
            budget,
            axes,
            workers_option("local processes (default: all cores)"),
            videos,
            fresh_option(),
        ],
    )
    design.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the design method into its folder; print the summary of its checks."""
    from mjhand.design import DesignOptions, run_design, summary_lines
    from mjhand.lock import hold
    from mjhand.search import load_space

    if args.spec is not None and (args.length is not None or args.breadth is not None):
        raise MjhandError("--spec: accepted alone, or --length with --breadth; not both")
    spec = hand_spec_from_flags(args.spec) if args.spec is not None else None
    if (args.length is None) != (args.breadth is None):
        raise MjhandError("--length and --breadth: accepted together; give both")
    if args.length is not None:
        from mjhand.placement import check_sizes

        check_sizes(args.length, args.breadth)
    options = DesignOptions(
        space=load_space(args.space) if args.space is not None else None,
        workers=args.workers,
        videos=not args.no_videos,
        axes_candidates=args.thumb_axes,
    )
    if args.budget is not None:
        options.budget = args.budget
    if args.patience is not None:
        options.patience = args.patience or None
    name = spec.name if spec is not None else None
    if name is None:
        name = "child_hand" if args.length is None else f"hand_{args.length:g}x{args.breadth:g}"
    with hold(args.out or Path("design") / name, fresh=args.fresh) as out:
        summary = run_design(
            out, spec, length_mm=args.length, breadth_mm=args.breadth, options=options
        )
    print("\n".join(summary_lines(summary)))
    return EXIT_OK if all(summary["checks"].values()) else EXIT_FAILED
