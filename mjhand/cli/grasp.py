"""``mjhand grasp``: simulate the grasp repertoire (can, phone, balls, card, ...)."""

from __future__ import annotations

import argparse
import json
import sys

from mjhand.cli.common import EXIT_FAILED, EXIT_OK, hand_spec_from_flags
from mjhand.cli.parsers import (
    json_option,
    parent,
    selection_options,
    sources,
    thumb_base_option,
)
from mjhand.cli.values import NameOrFile, Number, OutputPath
from mjhand.errors import MjhandError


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
                help="shipped scenario names, or scenario files (TOML, in the shipped "
                "scenarios' format; named by their stem) (default: all)",
                type=NameOrFile("grasp scenario", _scenarios, "a scenario .toml file"),
            ),
            sources(
                "spec",
                "hand",
                hand_help="a described hand to grasp with through its own position actuators "
                "(the can and the phone; e.g. adroit, needs mjhand[robots])",
            ),
            thumb_base_option(
                "thumb base position [mm] and orientation about z [deg], overriding the spec "
                "(to compare two bases on the repertoire)"
            ),
            actuation,
            json_option(),
        ],
    )
    grasp.add_argument("--video", type=OutputPath((".mp4", ".gif")), help="MP4 of the check")
    outputs = grasp.add_mutually_exclusive_group()
    outputs.add_argument(
        "--out",
        type=OutputPath(),
        metavar="DIR",
        help="also write each scenario's result into DIR as it is checked: <name>.json (what "
        "--json prints for it) and <name>.png (the object held, from the same run)",
    )
    outputs.add_argument(
        "--renders",
        type=OutputPath(),
        metavar="DIR",
        help="write the renders of the scenarios named (default: all) into DIR, <name>.png "
        "and <name>.mp4, instead of checking them (with --hand: check them and write each "
        "one's PNG)",
    )
    grasp.set_defaults(run=run)


def _scenarios() -> list[str]:
    from mjhand import data

    return data.names("grasps")


def run(args: argparse.Namespace) -> int:
    """Simulate the scenarios (or write their renders); print one line each (or JSON)."""
    from mjhand.grasp import run_grasps, write_grasp_renders

    names = None if args.all else (args.names or None)
    if args.hand is not None:
        from mjhand.hand import prepared

        if args.thumb_base is not None:
            raise MjhandError(
                "--thumb-base: accepted only with --spec (a described hand fixes its base)"
            )
        # Through the hand's own actuators, without the torque bisections; --renders: each
        # one's still beside its result.
        results = run_grasps(
            prepared(args.hand),
            names,
            args.force_scale,
            args.friction,
            torque_margin=False,
            out_dir=args.out,
            images=args.renders,
        )
        return _report(args, results)
    spec = hand_spec_from_flags(args.spec, args.thumb_base)
    if args.renders is not None:
        paths = write_grasp_renders(spec, args.renders, names)
        print(f"wrote {len(paths)} files to {args.renders}")
        return EXIT_OK
    results = run_grasps(
        spec,
        names,
        args.force_scale,
        args.friction,
        args.video,
        not args.no_margin,
        out_dir=args.out,
    )
    return _report(args, results)


def _report(args: argparse.Namespace, results) -> int:
    """Print one line per result (or the JSON); say what ``--out`` holds; the exit status."""
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    else:
        for r in results:
            d = r.as_dict()
            verdict = "PASSED" if d["passed"] else f"FAILED: {d.get('failure')}"
            if not d["passed"] and d["held"]:
                verdict = f"held, {verdict}"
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
    if args.out is not None:
        where = sys.stderr if args.json else sys.stdout
        stills = sum(r.duration_s > 0 for r in results)  # none without a grasp pose
        print(
            f"wrote {_count(len(results), 'result')} and {_count(stills, 'still')} to {args.out}",
            file=where,
        )
    return EXIT_OK if all(r.passed for r in results) else EXIT_FAILED


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"
