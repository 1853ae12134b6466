"""``mjhand gesture``: list, check, render and play the scripted gesture library."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from mjhand.cli.common import EXIT_FAILED, EXIT_OK, hand_spec_from_flags
from mjhand.cli.parsers import (
    HAND_HELP,
    Parser,
    json_option,
    out_option,
    selection_options,
    sources,
)
from mjhand.cli.values import InputPath
from mjhand.errors import MjhandError, check_name


def add_parser(commands) -> None:
    """Add ``gesture`` and its actions (list, check, render, play) to ``commands``."""
    gesture = commands.add_parser(
        "gesture",
        help="the scripted gesture library",
        description="List, check, render and play the gestures in gestures/.",
        parents=[
            sources(
                "spec",
                "hand",
                hand_help=HAND_HELP
                + "; check only: the pose checks of the gestures whose joints map",
            )
        ],
    )
    gesture.add_argument(
        "--library",
        type=InputPath("a folder of gesture files", folder=True),
        metavar="DIR",
        help="a folder of gesture files (default: the built-in gestures/)",
    )
    actions = gesture.add_subparsers(dest="action", required=True, parser_class=Parser)
    actions.add_parser("list", help="list gestures and sequences").set_defaults(run=run_list)
    check = actions.add_parser(
        "check",
        help="check that gestures are reachable (exit 1 if any is not)",
        parents=[selection_options("NAME", "every gesture"), json_option()],
    )
    check.set_defaults(run=run_check)
    render_one = actions.add_parser(
        "render",
        help="render gestures to PNG",
        parents=[
            selection_options("NAME", "every gesture, the gallery and every sequence's video"),
            out_option("PNG file (one gesture) or folder (default: renders/gestures)"),
        ],
    )
    render_one.set_defaults(run=run_render)
    play = actions.add_parser(
        "play",
        help="play a sequence through the actuators to video",
        parents=[
            out_option(
                "MP4 or GIF file (default: renders/gestures/<sequence>.mp4)", (".mp4", ".gif")
            )
        ],
    )
    play.add_argument("sequence")
    play.set_defaults(run=run_play)


def _check_names(args: argparse.Namespace) -> None:
    """Refuse a gesture or sequence name the library does not hold, before any model is
    built (the names are read from the files alone)."""
    from mjhand.gestures.library import library_names

    gestures, sequences = library_names(args.library)
    for name in getattr(args, "names", None) or []:
        check_name("gesture", name, gestures)
    if getattr(args, "sequence", None) is not None:
        check_name("sequence", args.sequence, sequences)


def _library(args: argparse.Namespace):
    from mjhand.gestures import GestureSolver, load_library
    from mjhand.model import build_model

    if args.hand is not None:
        raise MjhandError(f"--hand: accepted only with gesture check, not {args.action}")
    _check_names(args)
    model = build_model(hand_spec_from_flags(args.spec)).compile()
    gestures, sequences = load_library(model, args.library)
    return GestureSolver(model), gestures, sequences


def _names(args, gestures) -> list[str]:
    if args.all:
        return list(gestures)
    if not args.names:
        raise MjhandError("gesture: name at least one gesture, or --all")
    for name in args.names:
        check_name("gesture", name, gestures)
    return args.names


def run_list(args: argparse.Namespace) -> int:
    """``gesture list``: one line per gesture and sequence."""
    _, gestures, sequences = _library(args)
    for name, g in gestures.items():
        print(f"{name:14s} {g.description}")
    for name, s in sequences.items():
        print(f"{name:14s} sequence, {s.duration_s:g} s: {s.description}")
    return EXIT_OK


def run_check(args: argparse.Namespace) -> int:
    """``gesture check``: whether each gesture is reachable (on ``--hand``: its pose checks)."""
    if args.hand is not None:
        return _check_hand(args)
    solver, gestures, _ = _library(args)
    results = [solver.check(gestures[name]) for name in _names(args, gestures)]
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    else:
        for r in results:
            print(_check_line(r, f"settles in {r.dynamic['settle_s']} s"))
    return EXIT_OK if all(r.reachable for r in results) else EXIT_FAILED


def _check_hand(args: argparse.Namespace) -> int:
    """The pose checks on a described hand, for the gestures whose joints map onto it."""
    from mjhand.gestures import GestureSolver, map_library
    from mjhand.hand import prepared

    _check_names(args)
    model = prepared(args.hand).model
    gestures, unmapped = map_library(model, args.library)
    if args.all:
        names = list(gestures)
    else:
        if not args.names:
            raise MjhandError("gesture: name at least one gesture, or --all")
        for name in args.names:
            if name not in gestures and name not in unmapped:
                known = ", ".join([*gestures, *unmapped])
                raise MjhandError(f"gesture {name!r} does not exist; accepted: {known}")
        names = [n for n in args.names if n in gestures]
        unmapped = {n: unmapped[n] for n in args.names if n in unmapped}
    solver = GestureSolver(model, dynamic=False)
    results = [solver.check(gestures[name]) for name in names]
    if args.json:
        out = {"checked": [r.as_dict() for r in results], "not_mapped": unmapped}
        print(json.dumps(out, indent=2))
    else:
        for r in results:
            print(_check_line(r, "pose checks"))
        for name, reason in unmapped.items():
            print(f"{name:14s} does not map: {reason}")
    return EXIT_OK if all(r.reachable for r in results) else EXIT_FAILED


def _check_line(r, how: str) -> str:
    """One line of ``gesture check``: the gesture, ``how`` it was checked, its verdict."""
    verdict = "reachable" if r.reachable else "NOT reachable: " + "; ".join(r.failures)
    return f"{r.name:14s} {how}, min distance {r.kinematic['min_distance_mm']:.2f} mm: {verdict}"


def run_render(args: argparse.Namespace) -> int:
    """``gesture render``: one PNG per gesture (``--all``: the whole gallery and the videos)."""
    from mjhand.gestures import render_gesture, write_gesture_renders
    from mjhand.render import write_png

    solver, gestures, sequences = _library(args)
    if args.all:
        out = args.out or Path("renders") / "gestures"
        if out.suffix.lower() == ".png":
            raise MjhandError(f"--out {out}: one file for every gesture; give a folder")
        paths = write_gesture_renders(solver, gestures, sequences, out)
        print(f"wrote {len(paths)} files to {out}")
        return EXIT_OK
    names = _names(args, gestures)
    if args.out is not None and args.out.suffix.lower() == ".png" and len(names) > 1:
        raise MjhandError(f"--out {args.out}: one file for {len(names)} gestures; give a folder")
    for name in names:
        if args.out is not None and args.out.suffix.lower() == ".png":
            path = args.out
        else:
            path = (args.out or Path("renders") / "gestures") / f"{name}.png"
        gesture = gestures[name]
        write_png(render_gesture(solver.model, solver.pose(gesture), gesture.camera), path)
        print(f"wrote {path}")
    return EXIT_OK


def run_play(args: argparse.Namespace) -> int:
    """``gesture play``: a sequence through the actuators, to MP4 or GIF."""
    from mjhand.gestures import play_sequence
    from mjhand.render import write_video

    solver, gestures, sequences = _library(args)
    check_name("sequence", args.sequence, sequences)
    sequence = sequences[args.sequence]
    out = args.out or Path("renders") / "gestures" / f"{sequence.name}.mp4"
    poses = {name: solver.pose(gestures[name]) for name in {s.gesture for s in sequence.steps}}
    frames, figures = play_sequence(solver, sequence, poses, render=True)
    write_video(frames, out, sequence.fps)
    print(
        f"wrote {out}: {figures['frames']} frames at {sequence.fps} fps, "
        f"{figures['duration_s']} s, {figures['warnings']} MuJoCo warnings"
    )
    return EXIT_OK if figures["warnings"] == 0 else EXIT_FAILED
