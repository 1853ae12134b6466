"""``mjhand grasp``: simulate the grasp repertoire (can, phone, balls, card, ...)."""

from __future__ import annotations

import argparse
import json

from mjhand.cli.common import EXIT_FAILED, EXIT_OK, load_spec
from mjhand.cli.parsers import (
    json_option,
    parent,
    selection_options,
    spec_option,
    thumb_base_option,
)
from mjhand.cli.values import Name, Number, OutputPath


def add_parser(commands) -> None:
    """Add ``grasp`` to the subcommands ``commands``."""
    actuation = parent()
    actuation.add_argument(
        "--force-scale",
        type=Number(0.0, 100.0, lo_open=True),
        default=1.0,
        help="multiply every actuator's force limit",
    )
    actuation.add_argument(
        "--friction",
        type=Number(0.0, 10.0, lo_open=True),
        help="sliding friction of hand and object",
    )
    actuation.add_argument("--no-margin", action="store_true", help="skip the torque bisection")
    grasp = commands.add_parser(
        "grasp",
        help="simulate the grasp repertoire (can, phone, balls, card, ...)",
        description="Close the hand on the object, lift 100 mm, hold 2 s, shake; exit status 1 "
        "when a scenario fails (or is held by other chains than it names). Reports slip, "
        "contacts and forces per chain, epsilon and volume, and the smallest torques that "
        "still hold.",
        parents=[
            selection_options(
                "SCENARIO",
                "every scenario",
                help="scenario names (default: all)",
                type=Name("grasp scenario", _scenarios),
            ),
            spec_option(),
            thumb_base_option(
                "thumb base position [mm] and orientation about z [deg], overriding the spec "
                "(to compare two bases on the repertoire)"
            ),
            actuation,
            json_option(),
        ],
    )
    grasp.add_argument("--video", type=OutputPath((".mp4", ".gif")), help="MP4 of the check")
    grasp.add_argument(
        "--renders",
        type=OutputPath(),
        metavar="DIR",
        help="write every scenario's PNG and MP4 renders into DIR",
    )
    grasp.set_defaults(run=run)


def _scenarios() -> list[str]:
    from mjhand import data

    return data.names("grasps")


def run(args: argparse.Namespace) -> int:
    """Simulate the scenarios (or write their renders); print one line each (or JSON)."""
    from mjhand.grasp import run_grasps, write_grasp_renders

    spec = load_spec(args.spec, args.thumb_base)
    if args.renders is not None:
        paths = write_grasp_renders(spec, args.renders)
        print(f"wrote {len(paths)} files to {args.renders}")
        return EXIT_OK
    names = None if args.all else (args.names or None)
    results = run_grasps(
        spec, names, args.force_scale, args.friction, args.video, not args.no_margin
    )
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    else:
        for r in results:
            d = r.as_dict()
            verdict = "PASSED" if d["passed"] else f"FAILED: {d.get('failure')}"
            torque = (
                f", holds down to {d['min_force_scale']:.3f} x the force limits"
                if d["min_force_scale"] is not None
                else ""
            )
            q = d["quality"]
            quality = "" if q is None else f", epsilon L1 {q['epsilon_l1']:.3f}"
            print(
                f"{d['object']}: slip {d['max_slip_mm']:.2f} mm / {d['max_slip_deg']:.2f} deg, "
                f"{d['contacts']} contacts, {d['normal_force_n']:.1f} N{quality}{torque}: "
                f"{verdict}"
            )
    return EXIT_OK if all(r.passed for r in results) else EXIT_FAILED
