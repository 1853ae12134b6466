"""``mjhand thumb-axes``: search the thumb's joint axes and pulp, keeping the Pareto front."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mjhand.cli.common import EXIT_OK, hand_spec_from_flags, kapandji_settings
from mjhand.cli.parsers import (
    fresh_option,
    ik_options,
    json_option,
    out_option,
    parent,
    scheduler_option,
    spec_option,
    workers_option,
)
from mjhand.cli.values import Number
from mjhand.errors import MjhandError
from mjhand.names import CMC_ORDERS


def add_parser(commands) -> None:
    """Add ``thumb-axes`` to the subcommands ``commands``."""
    space = parent()
    space.add_argument(
        "--candidates",
        type=Number(1, 100_000, integer=True),
        default=100,
        metavar="N",
        help="candidate axis sets, the spec's own included (first)",
    )
    space.add_argument(
        "--spread",
        type=Number(0.0, 180.0, "deg", lo_open=True),
        default=30.0,
        metavar="DEG",
        help="each axis angle (azimuth, elevation) drawn within this of the spec's [deg]",
    )
    space.add_argument(
        "--pulp",
        type=Number(0.0, 90.0, "deg"),
        nargs=2,
        default=[30.0, 90.0],
        metavar=("LO", "HI"),
        help="the pulp angle drawn in LO..HI [deg]",
    )
    space.add_argument(
        "--orders",
        choices=CMC_ORDERS,
        nargs="+",
        default=list(CMC_ORDERS),
        metavar="ORDER",
        help="the CMC hinge orders drawn: abd_flex (abduction nearer the wrist), flex_abd "
        "(default: both)",
    )
    space.add_argument(
        "--rounds",
        type=Number(1, 20, integer=True),
        default=1,
        metavar="R",
        help="rounds: after the first, each scores --candidates more around the front so "
        "far, within half the previous spread",
    )
    axes = commands.add_parser(
        "thumb-axes",
        help="search the thumb's joint axes, CMC order and pulp: 16 targets, clinical score, "
        "lateral pinch, gestures, TOI",
        description="Seeded random thumb axes (two angles each in the thumb base frame), CMC "
        "hinge orders and pulp angles around the spec's, each scored by the real tests: the "
        "Kapandji test (16 targets, clinical positions 1-10), the card's lateral pinch "
        "(contact physics), the gesture library and the TOI at the spec's base. Keeps the "
        "Pareto front of the five; writes candidates.csv, front.csv, front.json and "
        "front.png. Resumable: a run again into the same --out reads back what is done. "
        "--seed draws the candidates and seeds the IK.",
        parents=[
            spec_option(),
            out_option("output folder (default: thumb_axes/<spec name>)"),
            space,
            ik_options("pulp-to-target tolerance [mm]"),
            workers_option("local processes scoring candidates (default: all cores)"),
            scheduler_option(),
            fresh_option(),
            json_option("print front.json"),
        ],
    )
    axes.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Search into the output folder (held against a second run); print the front."""
    from mjhand.lock import hold
    from mjhand.search.axis_space import AxisSpace

    lo, hi = args.pulp
    if lo > hi:  # refused before any folder is made
        raise MjhandError(f"--pulp {lo:g} {hi:g}: LO above HI; accepted: LO <= HI, in 0..90 deg")
    space = AxisSpace(args.spread, (lo, hi), tuple(dict.fromkeys(args.orders)))
    spec = hand_spec_from_flags(args.spec)
    with hold(args.out or Path("thumb_axes") / spec.name, fresh=args.fresh) as out:
        from mjhand.progress import Progress
        from mjhand.runner import Runner
        from mjhand.search.axes import run_axes
        from mjhand.search.axes_files import front_table, write_axes
        from mjhand.search.journal import FILE as JOURNAL

        with Runner(args.workers, args.scheduler) as runner:
            result = run_axes(
                spec,
                args.candidates,
                space=space,
                rounds=args.rounds,
                settings=kapandji_settings(args),
                runner=runner,
                journal=out / JOURNAL,
                progress=Progress,
            )
        write_axes(result, out)
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
    else:
        print(front_table(result))
        print(f"wrote {out}/candidates.csv, front.csv, front.json and front.png")
    return EXIT_OK
