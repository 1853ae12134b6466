"""``mjhand kapandji``: the 16-target Kapandji test on a spec, a model file or a hand."""

from __future__ import annotations

import argparse
import json

from mjhand.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    compile_model,
    hand_spec_from_flags,
    kapandji_settings,
)
from mjhand.cli.parsers import (
    ik_options,
    json_option,
    sources,
    target_option,
    thumb_base_option,
)
from mjhand.cli.values import OutputPath
from mjhand.errors import MjhandError


def add_parser(commands) -> None:
    """Add ``kapandji`` to the subcommands ``commands``."""
    kapandji = commands.add_parser(
        "kapandji",
        help="run the 16-target Kapandji test",
        description="Can the thumb touch the MCP, PIP, DIP and tip of every finger? Exit "
        "status 0 when all 16 targets are reached, 1 when not.",
        parents=[
            sources("spec", "model", "hand", model_help="an MJCF file following mjhand's names"),
            thumb_base_option(
                "thumb base position [mm] and orientation about z [deg], overriding the spec"
            ),
            target_option("FINGER_POSITION", "run only these targets, e.g. index_tip (repeatable)"),
            ik_options(),
            json_option(),
        ],
    )
    kapandji.add_argument(
        "--render",
        type=OutputPath(),
        metavar="DIR",
        help="write one PNG per target and a contact sheet",
    )
    kapandji.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the test; print its table (or JSON) and write its images."""
    from mjhand.metrics.kapandji import render_kapandji, run_kapandji, thumb_base_of

    if (args.model is not None or args.hand is not None) and args.thumb_base is not None:
        raise MjhandError("--thumb-base: accepted only with --spec (a model file fixes its base)")
    if args.hand is not None:
        return _run_hand(args)
    if args.spec is not None or args.model is None:
        args.spec_obj = hand_spec_from_flags(args.spec, args.thumb_base)
    model = _compile_kapandji(args)
    result = run_kapandji(
        model,
        settings=kapandji_settings(args),
        thumb_base=thumb_base_of(model) if args.model is not None else args.spec_obj.thumb.base,
        targets=args.target,
    )
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
    else:
        print(result.table())
    if args.render is not None:
        paths = render_kapandji(model, result, args.render)
        if not args.json:
            print(f"wrote {len(paths)} images to {args.render}")
    return EXIT_OK if result.passed else EXIT_FAILED


def _run_hand(args: argparse.Namespace) -> int:
    from mjhand.hand import prepared
    from mjhand.metrics.kapandji import render_kapandji, run_kapandji, thumb_base_of

    hand = prepared(args.hand)
    model = hand.model
    # A thumb base is the metacarpal in the palm frame: mjhand's hands have one.
    metacarpal = model.body("thumb_metacarpal").id
    own_base = model.body_parentid[metacarpal] == model.body("palm").id
    result = run_kapandji(
        model,
        settings=kapandji_settings(args),
        thumb_base=thumb_base_of(model) if own_base else None,
        targets=args.target,
    )
    print(json.dumps(result.as_dict(), indent=2) if args.json else result.table())
    if args.render is not None:
        paths = render_kapandji(model, result, args.render)
        if not args.json:
            print(f"wrote {len(paths)} images to {args.render}")
    return EXIT_OK if result.passed else EXIT_FAILED


def _compile_kapandji(args: argparse.Namespace):
    from mjhand.model import build_model

    if args.model is not None:
        return compile_model(args)
    return build_model(args.spec_obj).compile()
