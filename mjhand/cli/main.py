"""The ``mjhand`` command: a thin layer over the library.

Each subcommand parses its arguments and calls one library function. Bad input exits with
status 2 and a one-line message naming the field, the value and what is accepted; an
environment fault (an output that cannot be written) with status 1 and a line naming the
path and the reason; SIGINT, SIGTERM and SIGHUP with 128 + the signal (130, 143, 129).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

import mjhand
from mjhand.errors import MjhandError
from mjhand.lifecycle import exit_status, signals

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2


HAND_HELP = (
    "a hand description TOML (or a model folder holding hand.toml), or a shipped one: "
    "myohand (needs mjhand[human]), child_hand"
)

FRESH_HELP = (
    "start afresh: move an existing --out folder aside to DIR.old-N instead of resuming its journal"
)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``mjhand build: error: ...``."""

    def error(self, message: str):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="mjhand", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"mjhand {mjhand.__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    build = commands.add_parser(
        "build",
        help="generate the MJCF model folder of a hand",
        description="Write hand.xml, scene.xml, README.md (model card), spec.toml, hand.toml "
        "(its hand description) and hand.png.",
    )
    build.add_argument("--spec", type=Path, help="hand spec TOML (default: the child hand)")
    build.add_argument("--out", type=Path, help="output folder (default: models/<spec name>)")
    build.add_argument("--json", action="store_true", help="print a JSON summary")
    build.set_defaults(run=_build)

    render = commands.add_parser(
        "render",
        help="render a hand pose to PNG",
        description="Render a named camera of a hand at a keyframe or joint angles.",
    )
    source = render.add_mutually_exclusive_group()
    source.add_argument("--model", type=Path, help="an MJCF file (hand.xml or scene.xml)")
    source.add_argument("--spec", type=Path, help="hand spec TOML (default: the child hand)")
    render.add_argument("--camera", default="perspective", help="camera name")
    pose = render.add_mutually_exclusive_group()
    pose.add_argument(
        "--qpos",
        type=float,
        nargs="+",
        metavar="DEG",
        help="all joint angles in qpos order [deg]",
    )
    pose.add_argument("--key", default=None, help="keyframe name (default: home)")
    render.add_argument("--width", type=int, default=640, help="image width [px]")
    render.add_argument("--height", type=int, default=480, help="image height [px]")
    render.add_argument("--out", type=Path, required=True, help="PNG file to write")
    render.set_defaults(run=_render)

    kapandji = commands.add_parser(
        "kapandji",
        help="run the 16-target Kapandji test",
        description="Can the thumb touch the MCP, PIP, DIP and tip of every finger? Exit "
        "status 0 when all 16 targets are reached, 1 when not.",
    )
    source = kapandji.add_mutually_exclusive_group()
    source.add_argument("--spec", type=Path, help="hand spec TOML (default: the child hand)")
    source.add_argument("--model", type=Path, help="an MJCF file following mjhand's names")
    source.add_argument("--hand", metavar="FILE|NAME", help=HAND_HELP)
    kapandji.add_argument(
        "--thumb-base",
        type=float,
        nargs=4,
        metavar=("X", "Y", "Z", "THETA"),
        help="thumb base position [mm] and orientation about z [deg], overriding the spec",
    )
    kapandji.add_argument(
        "--target",
        action="append",
        metavar="FINGER_POSITION",
        help="run only these targets, e.g. index_tip (repeatable)",
    )
    kapandji.add_argument("--tol", type=float, default=1.0, help="position tolerance [mm]")
    kapandji.add_argument("--eps", type=float, default=0.5, help="accepted overlap [mm]")
    kapandji.add_argument("--seed", type=int, default=0, help="seed of the random IK starts")
    kapandji.add_argument("--json", action="store_true", help="print JSON")
    kapandji.add_argument(
        "--render", type=Path, metavar="DIR", help="write one PNG per target and a contact sheet"
    )
    kapandji.set_defaults(run=_kapandji)

    toi = commands.add_parser(
        "toi",
        help="the Thumb Opposability Index of a thumb base",
        description="Volumes the thumb tip shares with each finger's MCP, PIP, DIP and tip over "
        "their joint spaces; TOI and the relative standard deviation across the fingers.",
    )
    source = toi.add_mutually_exclusive_group()
    source.add_argument("--spec", type=Path, help="hand spec TOML (default: the child hand)")
    source.add_argument("--hand", metavar="FILE|NAME", help=HAND_HELP)
    toi.add_argument(
        "--thumb-base",
        type=float,
        nargs=4,
        metavar=("X", "Y", "Z", "THETA"),
        help="thumb base position [mm] and orientation about z [deg]",
    )
    toi.add_argument("--cell", type=float, default=2.0, help="grid cell edge [mm]")
    toi.add_argument("--json", action="store_true", help="print JSON")
    toi.set_defaults(run=_toi)

    compare = commands.add_parser(
        "compare",
        help="the same tests on several hands, side by side",
        description="The 16-target Kapandji test, the clinical score, TOI, sigma_r, the "
        "per-finger volumes and the hand's length and breadth of each hand; writes "
        "DIR/compare.md, DIR/compare.json and DIR/<hand>/contact_sheet.png.",
    )
    compare.add_argument(
        "--hand", action="append", required=True, metavar="FILE|NAME", help=HAND_HELP
    )
    compare.add_argument("--out", type=Path, default=Path("compare"), help="output folder")
    compare.add_argument("--tol", type=float, default=1.0, help="position tolerance [mm]")
    compare.add_argument("--eps", type=float, default=0.5, help="accepted overlap [mm]")
    compare.add_argument("--seed", type=int, default=0, help="seed of the random IK starts")
    compare.add_argument("--json", action="store_true", help="print compare.json")
    compare.set_defaults(run=_compare)

    design = commands.add_parser(
        "design",
        help="the whole method on one hand: search, model, checks, renders and a report",
        description="Place the fingers (with --length/--breadth), search the thumb base, "
        "build the model, run the Kapandji test, TOI, the gestures and the grasps, and write "
        "DIR/report/index.html and DIR/summary.json. With no arguments: the built-in child "
        "hand. Exit status 0 when every check passes, 1 when one fails.",
    )
    design.add_argument("--spec", type=Path, help="hand spec TOML")
    design.add_argument("--length", type=float, metavar="MM", help="hand length to place")
    design.add_argument("--breadth", type=float, metavar="MM", help="hand breadth to place")
    design.add_argument("--space", type=Path, help="search space TOML (default: scaled)")
    design.add_argument("--out", type=Path, help="output folder (default: design/<spec name>)")
    design.add_argument(
        "--budget",
        type=int,
        help="Kapandji verifications the search may spend, highest TOI first "
        "(default 60: mjhand.design.DEFAULT_BUDGET)",
    )
    design.add_argument("--workers", type=int, help="local processes (default: all cores)")
    design.add_argument(
        "--no-videos",
        action="store_true",
        help="skip the grasp and gesture-sequence videos (the images are kept)",
    )
    design.add_argument("--fresh", action="store_true", help=FRESH_HELP)
    design.set_defaults(run=_design)

    place = commands.add_parser(
        "place",
        help="place the four fingers of a hand of a given size",
        description="Link lengths, finger bases and inclinations from a hand length and "
        "breadth (design-method.md sections 3-4); prints them beside the paper's table and "
        "writes a spec TOML the rest of mjhand reads.",
    )
    place.add_argument("--length", type=float, required=True, metavar="MM", help="wrist to tip")
    place.add_argument("--breadth", type=float, required=True, metavar="MM", help="across MCPs")
    place.add_argument("--links", type=Path, help="TOML table of link lengths and widths")
    place.add_argument("--out", type=Path, help="spec TOML to write")
    place.add_argument("--json", action="store_true", help="print the placement as JSON")
    place.set_defaults(run=_place)

    search = commands.add_parser(
        "search",
        help="search the thumb base: Kapandji test, TOI and balance over a space",
        description="Every base of the space through the Kapandji test; the best is the "
        "highest TOI among those that pass with sigma_r under the threshold. Writes "
        "candidates.csv, best.json and PNG maps. Exit status 0 when a base is found, 1 "
        "when none passes.",
    )
    search.add_argument("--spec", type=Path, help="hand spec TOML (default: the child hand)")
    search.add_argument(
        "--space", type=Path, help="search space TOML (default: mjhand's, scaled to the hand)"
    )
    search.add_argument("--out", type=Path, help="output folder (default: search/<spec name>)")
    search.add_argument(
        "--exact", action="store_true", help="no shortcut: the whole test on every base"
    )
    search.add_argument("--tol", type=float, default=1.0, help="pulp-to-target tolerance [mm]")
    search.add_argument("--eps", type=float, default=0.5, help="accepted overlap [mm]")
    search.add_argument("--seed", type=int, default=0, help="seed of the random IK starts")
    search.add_argument(
        "--target",
        action="append",
        metavar="NAME",
        help="only these Kapandji targets, e.g. index_tip (repeatable; default: all 16)",
    )
    search.add_argument(
        "--method",
        choices=("grid", "de"),
        default="grid",
        help="grid: every base of the space; de: differential evolution over its box",
    )
    search.add_argument("--generations", type=int, default=30, help="de: generations")
    search.add_argument(
        "--population", type=int, default=10, help="de: population per dimension (4)"
    )
    search.add_argument(
        "--workers", type=int, help="local processes for the Kapandji tests (default: all cores)"
    )
    search.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on a dask.distributed cluster (tcp://host:8786), or 'local' for a "
        "LocalCluster of --workers processes",
    )
    search.add_argument("--fresh", action="store_true", help=FRESH_HELP)
    search.add_argument("--json", action="store_true", help="print best.json")
    search.set_defaults(run=_search)

    grasp = commands.add_parser(
        "grasp",
        help="simulate the grasp repertoire (can, phone, balls, card, ...)",
        description="Close the hand on the object, lift 100 mm, hold 2 s, shake; exit status 1 "
        "when a scenario fails (or is held by other chains than it names). Reports slip, "
        "contacts and forces per chain, epsilon and volume, and the smallest torques that "
        "still hold.",
    )
    grasp.add_argument("names", nargs="*", metavar="SCENARIO", help="scenario names (default: all)")
    grasp.add_argument("--all", action="store_true", help="every scenario")
    grasp.add_argument("--spec", type=Path, help="hand spec TOML (default: the child hand)")
    grasp.add_argument(
        "--thumb-base",
        type=float,
        nargs=4,
        metavar=("X", "Y", "Z", "THETA"),
        help="thumb base position [mm] and orientation about z [deg], overriding the spec "
        "(to compare two bases on the repertoire)",
    )
    grasp.add_argument(
        "--force-scale", type=float, default=1.0, help="multiply every actuator's force limit"
    )
    grasp.add_argument("--friction", type=float, help="sliding friction of hand and object")
    grasp.add_argument("--no-margin", action="store_true", help="skip the torque bisection")
    grasp.add_argument("--json", action="store_true", help="print JSON")
    grasp.add_argument("--video", type=Path, help="MP4 of the check")
    grasp.add_argument(
        "--renders",
        type=Path,
        metavar="DIR",
        help="write every scenario's PNG and MP4 renders into DIR",
    )
    grasp.set_defaults(run=_grasp)

    gesture = commands.add_parser(
        "gesture",
        help="the scripted gesture library",
        description="List, check, render and play the gestures in gestures/.",
    )
    source = gesture.add_mutually_exclusive_group()
    source.add_argument("--spec", type=Path, help="hand spec TOML (default: the child hand)")
    source.add_argument(
        "--hand",
        metavar="FILE|NAME",
        help=HAND_HELP + "; check only: the pose checks of the gestures whose joints map",
    )
    gesture.add_argument(
        "--library",
        type=Path,
        metavar="DIR",
        help="a folder of gesture files (default: the built-in gestures/)",
    )
    actions = gesture.add_subparsers(dest="action", required=True, parser_class=_Parser)
    actions.add_parser("list", help="list gestures and sequences").set_defaults(run=_gesture_list)
    check = actions.add_parser(
        "check", help="check that gestures are reachable (exit 1 if any is not)"
    )
    check.add_argument("names", nargs="*", metavar="NAME")
    check.add_argument("--all", action="store_true", help="every gesture")
    check.add_argument("--json", action="store_true", help="print JSON")
    check.set_defaults(run=_gesture_check)
    render_one = actions.add_parser("render", help="render gestures to PNG")
    render_one.add_argument("names", nargs="*", metavar="NAME")
    render_one.add_argument(
        "--all", action="store_true", help="every gesture, the gallery and every sequence's video"
    )
    render_one.add_argument(
        "--out", type=Path, help="PNG file (one gesture) or folder (default: renders/gestures)"
    )
    render_one.set_defaults(run=_gesture_render)
    play = actions.add_parser("play", help="play a sequence through the actuators to video")
    play.add_argument("sequence")
    play.add_argument(
        "--out", type=Path, help="MP4 or GIF file (default: renders/gestures/<sequence>.mp4)"
    )
    play.set_defaults(run=_gesture_play)
    return parser


def _load_spec(path: Path | None):
    from mjhand.spec import default_spec, load_spec

    return default_spec() if path is None else load_spec(path)


def _build(args: argparse.Namespace) -> int:
    from mjhand.build import build_model_dir

    spec = _load_spec(args.spec)
    out = args.out if args.out is not None else Path("models") / spec.name
    out, summary = build_model_dir(spec, out)
    if args.json:
        print(json.dumps({**summary.as_dict(), "out": str(out)}, indent=2))
    else:
        print(
            f"{summary.name}: {summary.dofs} DoFs, {summary.joints} joints, "
            f"{summary.actuators} actuators, {summary.mass_kg * 1000:.1f} g, "
            f"{summary.length_mm:.1f} mm long, {summary.breadth_mm:.1f} mm broad"
        )
        print(f"wrote {out}/hand.xml, scene.xml, README.md, spec.toml, hand.toml, hand.png")
    return EXIT_OK


def _render(args: argparse.Namespace) -> int:
    import mujoco
    import numpy as np

    from mjhand.render import render_configuration, write_png
    from mjhand.units import rad_from_deg

    if args.out.suffix.lower() != ".png":
        raise MjhandError(f"--out {args.out}: accepted: a file name ending in .png")
    model = _compile(args)
    if args.qpos is not None:
        if len(args.qpos) != model.nq:
            raise MjhandError(
                f"--qpos: {len(args.qpos)} values given; accepted: {model.nq} joint angles [deg]"
            )
        if not np.isfinite(args.qpos).all():  # NaN crashes MuJoCo's renderer
            raise MjhandError(
                f"--qpos {' '.join(f'{v:g}' for v in args.qpos)}: accepted: finite joint "
                "angles [deg]"
            )
        qpos = rad_from_deg(np.array(args.qpos))
    else:
        key = args.key or "home"
        key_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, key)
        if key_id < 0:
            names = [model.key(i).name for i in range(model.nkey)]
            raise MjhandError(f"--key {key!r} does not exist; available: {', '.join(names)}")
        qpos = model.key_qpos[key_id]
    image = render_configuration(model, qpos, args.camera, args.width, args.height)
    write_png(image, args.out)
    print(f"wrote {args.out} ({args.width}x{args.height}, camera {args.camera})")
    return EXIT_OK


def _compile(args: argparse.Namespace):
    import mujoco

    from mjhand.errors import ModelError
    from mjhand.model import build_model

    if args.model is None:
        return build_model(_load_spec(args.spec)).compile()
    if not args.model.is_file():
        raise ModelError(f"--model {args.model}: no such file")
    try:
        return mujoco.MjModel.from_xml_path(str(args.model))
    except ValueError as exc:
        message = " ".join(str(exc).split())
        raise ModelError(f"--model {args.model}: does not compile: {message}") from None


def _check_tolerances(args: argparse.Namespace) -> None:
    if not args.tol > 0 or args.tol > 50:
        raise MjhandError(f"--tol {args.tol}: accepted: > 0 and <= 50 mm")
    if not 0 <= args.eps <= 10:
        raise MjhandError(f"--eps {args.eps}: accepted: 0 .. 10 mm")


def _kapandji(args: argparse.Namespace) -> int:
    from mjhand.metrics.kapandji import render_kapandji, run_kapandji, thumb_base_of

    _check_tolerances(args)
    if (args.model is not None or args.hand is not None) and args.thumb_base is not None:
        raise MjhandError("--thumb-base: accepted only with --spec (a model file fixes its base)")
    if args.hand is not None:
        return _kapandji_hand(args)
    if args.spec is not None or args.model is None:
        spec = _load_spec(args.spec)
        if args.thumb_base is not None:
            spec = spec.with_thumb_base(*args.thumb_base)
        args.spec_obj = spec
    model = _compile_kapandji(args)
    result = run_kapandji(
        model,
        tol_mm=args.tol,
        eps_mm=args.eps,
        seed=args.seed,
        thumb_base=thumb_base_of(model),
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


def _kapandji_hand(args: argparse.Namespace) -> int:
    from mjhand.hand import prepared
    from mjhand.metrics.kapandji import render_kapandji, run_kapandji, thumb_base_of

    hand = prepared(args.hand)
    model = hand.model
    # A thumb base is the metacarpal in the palm frame: mjhand's hands have one.
    metacarpal = model.body("thumb_metacarpal").id
    own_base = model.body_parentid[metacarpal] == model.body("palm").id
    result = run_kapandji(
        model,
        tol_mm=args.tol,
        eps_mm=args.eps,
        seed=args.seed,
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
        return _compile(args)
    return build_model(args.spec_obj).compile()


def _toi(args: argparse.Namespace) -> int:
    from mjhand.metrics.opposability import thumb_opposability
    from mjhand.model.geometry import hand_geometry

    if not 0.25 <= args.cell <= 10:
        raise MjhandError(f"--cell {args.cell}: accepted: 0.25 .. 10 mm")
    if args.hand is not None:
        from mjhand.hand import prepared
        from mjhand.metrics.opposability import model_opposability

        if args.thumb_base is not None:
            raise MjhandError("--thumb-base: accepted only with --spec (a model fixes its base)")
        result = model_opposability(prepared(args.hand).model, cell_mm=args.cell)
    else:
        spec = _load_spec(args.spec)
        if args.thumb_base is not None:
            spec = spec.with_thumb_base(*args.thumb_base)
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


def _compare(args: argparse.Namespace) -> int:
    from mjhand.hand.compare import compare_hands, markdown

    _check_tolerances(args)
    figures = compare_hands(args.hand, args.out, tol_mm=args.tol, eps_mm=args.eps, seed=args.seed)
    if args.json:
        print((args.out / "compare.json").read_text(encoding="utf-8"), end="")
    else:
        print(markdown(figures), end="")
        print(f"wrote {args.out}/compare.md, compare.json and a contact sheet per hand")
    return EXIT_OK


def _design(args: argparse.Namespace) -> int:
    from mjhand.design import DesignOptions, run_design, summary_lines
    from mjhand.lock import hold
    from mjhand.search import load_space

    if args.spec is not None and (args.length is not None or args.breadth is not None):
        raise MjhandError("--spec: accepted alone, or --length with --breadth; not both")
    if args.budget is not None and args.budget < 0:
        raise MjhandError(f"--budget {args.budget}: accepted: 0 or more verifications")
    spec = _load_spec(args.spec) if args.spec is not None else None
    if (args.length is None) != (args.breadth is None):
        raise MjhandError("--length and --breadth: accepted together; give both")
    if args.length is not None:
        from mjhand.placement import check_sizes

        check_sizes(args.length, args.breadth)
    options = DesignOptions(
        space=load_space(args.space) if args.space is not None else None,
        workers=args.workers,
        videos=not args.no_videos,
    )
    if args.budget is not None:
        options.budget = args.budget
    name = spec.name if spec is not None else None
    if name is None:
        name = "child_hand" if args.length is None else f"hand_{args.length:g}x{args.breadth:g}"
    with hold(args.out or Path("design") / name, fresh=args.fresh) as out:
        summary = run_design(
            out, spec, length_mm=args.length, breadth_mm=args.breadth, options=options
        )
    print("\n".join(summary_lines(summary)))
    return EXIT_OK if all(summary["checks"].values()) else EXIT_FAILED


def _place(args: argparse.Namespace) -> int:
    from mjhand.placement import place_fingers, placement_table, write_placement

    placement = place_fingers(args.length, args.breadth, links=args.links)
    if args.json:
        print(json.dumps(placement.as_dict(), indent=2))
    else:
        print(placement_table(placement))
    if args.out is not None:
        write_placement(placement, args.out)
        print(f"spec written to {args.out}", file=sys.stderr if args.json else sys.stdout)
    return EXIT_OK


def _search(args: argparse.Namespace) -> int:
    from mjhand.lock import hold

    spec = _load_spec(args.spec)
    # The folder first, before the heavy imports: a second run into it is refused at once.
    with hold(args.out or Path("search") / spec.name, fresh=args.fresh) as out:
        from mjhand.names import TARGETS
        from mjhand.search import default_space, load_space, top_table

        _check_tolerances(args)
        targets = tuple(args.target or TARGETS)
        if args.method == "de" and args.exact:
            raise MjhandError("--exact: accepted only with --method grid")
        space = load_space(args.space) if args.space is not None else default_space(spec)
        settings = {"tol_mm": args.tol, "eps_mm": args.eps, "seed": args.seed, "targets": targets}
        result = _search_in(args, spec, space, out, settings)
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
    else:
        print(top_table(result))
        print(f"wrote {out}/candidates.csv, best.json and maps")
    return EXIT_OK if result.best is not None else EXIT_FAILED


def _search_in(args: argparse.Namespace, spec, space, out: Path, settings: dict):
    from mjhand.progress import Progress
    from mjhand.runner import Runner
    from mjhand.search import run_search, write_search
    from mjhand.search.journal import FILE as JOURNAL
    from mjhand.search.optimiser import run_optimiser

    with Runner(args.workers, args.scheduler) as runner:
        if args.method == "de":
            result = run_optimiser(
                spec,
                space,
                generations=args.generations,
                population=args.population,
                runner=runner,
                progress=Progress,
                **settings,
            )
        else:
            result = run_search(
                spec,
                space,
                exact=args.exact,
                runner=runner,
                journal=out / JOURNAL,
                progress=Progress,
                **settings,
            )
    write_search(result, out)
    return result


def _grasp(args: argparse.Namespace) -> int:
    from mjhand.grasp import run_grasps, write_grasp_renders

    spec = _load_spec(args.spec)
    if args.thumb_base is not None:
        try:
            spec = spec.with_thumb_base(*args.thumb_base)
        except MjhandError as exc:
            values = " ".join(f"{v:g}" for v in args.thumb_base)
            raise MjhandError(f"--thumb-base {values}: {exc}") from None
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


def _gesture_library(args: argparse.Namespace):
    from mjhand.gestures import GestureSolver, load_library
    from mjhand.model import build_model

    if args.hand is not None:
        raise MjhandError(f"--hand: accepted only with gesture check, not {args.action}")
    model = build_model(_load_spec(args.spec)).compile()
    if args.library is not None and not args.library.is_dir():
        raise MjhandError(f"--library {args.library}: no such folder")
    gestures, sequences = load_library(model, args.library)
    return GestureSolver(model), gestures, sequences


def _gesture_names(args, gestures) -> list[str]:
    if args.all:
        return list(gestures)
    if not args.names:
        raise MjhandError("gesture: name at least one gesture, or --all")
    for name in args.names:
        if name not in gestures:
            raise MjhandError(f"gesture {name!r} does not exist; accepted: {', '.join(gestures)}")
    return args.names


def _gesture_list(args: argparse.Namespace) -> int:
    _, gestures, sequences = _gesture_library(args)
    for name, g in gestures.items():
        print(f"{name:14s} {g.description}")
    for name, s in sequences.items():
        print(f"{name:14s} sequence, {s.duration_s:g} s: {s.description}")
    return EXIT_OK


def _gesture_check(args: argparse.Namespace) -> int:
    if args.hand is not None:
        return _gesture_check_hand(args)
    solver, gestures, _ = _gesture_library(args)
    results = [solver.check(gestures[name]) for name in _gesture_names(args, gestures)]
    if args.json:
        print(json.dumps([r.as_dict() for r in results], indent=2))
    else:
        for r in results:
            verdict = "reachable" if r.reachable else "NOT reachable: " + "; ".join(r.failures)
            print(
                f"{r.name:14s} settles in {r.dynamic['settle_s']} s, min distance "
                f"{r.kinematic['min_distance_mm']:.2f} mm: {verdict}"
            )
    return EXIT_OK if all(r.reachable for r in results) else EXIT_FAILED


def _gesture_check_hand(args: argparse.Namespace) -> int:
    """The pose checks on a described hand, for the gestures whose joints map onto it."""
    from mjhand.gestures import GestureSolver, map_library
    from mjhand.hand import prepared

    if args.library is not None and not args.library.is_dir():
        raise MjhandError(f"--library {args.library}: no such folder")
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
            verdict = "reachable" if r.reachable else "NOT reachable: " + "; ".join(r.failures)
            print(
                f"{r.name:14s} pose checks, min distance "
                f"{r.kinematic['min_distance_mm']:.2f} mm: {verdict}"
            )
        for name, reason in unmapped.items():
            print(f"{name:14s} does not map: {reason}")
    return EXIT_OK if all(r.reachable for r in results) else EXIT_FAILED


def _gesture_render(args: argparse.Namespace) -> int:
    from mjhand.gestures import render_gesture, write_gesture_renders
    from mjhand.render import write_png

    solver, gestures, sequences = _gesture_library(args)
    if args.all:
        out = args.out or Path("renders") / "gestures"
        if out.suffix.lower() == ".png":
            raise MjhandError(f"--out {out}: one file for every gesture; give a folder")
        paths = write_gesture_renders(solver, gestures, sequences, out)
        print(f"wrote {len(paths)} files to {out}")
        return EXIT_OK
    names = _gesture_names(args, gestures)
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


def _gesture_play(args: argparse.Namespace) -> int:
    from mjhand.gestures import play_sequence
    from mjhand.render import write_video

    solver, gestures, sequences = _gesture_library(args)
    if args.sequence not in sequences:
        raise MjhandError(
            f"sequence {args.sequence!r} does not exist; accepted: {', '.join(sequences)}"
        )
    sequence = sequences[args.sequence]
    out = args.out or Path("renders") / "gestures" / f"{sequence.name}.mp4"
    if out.suffix.lower() not in (".mp4", ".gif"):
        raise MjhandError(f"--out {out}: accepted: a file name ending in .mp4 or .gif")
    poses = {name: solver.pose(gestures[name]) for name in {s.gesture for s in sequence.steps}}
    frames, figures = play_sequence(solver, sequence, poses, render=True)
    write_video(frames, out, sequence.fps)
    print(
        f"wrote {out}: {figures['frames']} frames at {sequence.fps} fps, "
        f"{figures['duration_s']} s, {figures['warnings']} MuJoCo warnings"
    )
    return EXIT_OK if figures["warnings"] == 0 else EXIT_FAILED


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    args = _parser().parse_args(argv)
    command = f"mjhand {args.command}"
    try:
        with signals():
            status = args.run(args)
            sys.stdout.flush()  # here, so that a closed pipe is met below, not at exit
            return status
    except MjhandError as exc:
        print(f"{command}: error: {exc}", file=sys.stderr)
        return exc.exit_status
    except KeyboardInterrupt as exc:
        status, name = exit_status(exc)
        print(f"{command}: interrupted ({name}); finished results are kept", file=sys.stderr)
        return status
    except BrokenPipeError:
        # The reader of stdout went away (``| head``): stop quietly, as Unix tools do.
        _silence_stdout()
        return EXIT_FAILED
    except OSError as exc:  # an environment fault no library function named a path for
        from mjhand.io import describe

        where = f"{exc.filename}: " if exc.filename is not None else ""
        print(f"{command}: error: {where}{describe(exc, exc.filename)}", file=sys.stderr)
        return EXIT_FAILED


def _silence_stdout() -> None:
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


if __name__ == "__main__":
    sys.exit(main())
