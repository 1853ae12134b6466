"""``mjhand render``: render a hand pose to PNG."""

from __future__ import annotations

import argparse

from mjhand.cli.common import EXIT_OK, compile_model
from mjhand.cli.parsers import out_option, parent, sources
from mjhand.cli.values import Number
from mjhand.errors import MjhandError, check_name


def _view_options() -> argparse.ArgumentParser:
    """The camera, the pose (joint angles or a keyframe) and the image size."""
    view = parent()
    view.add_argument("--camera", default="perspective", help="camera name")
    pose = view.add_mutually_exclusive_group()
    pose.add_argument(
        "--qpos",
        type=Number(-360.0, 360.0, "deg"),
        nargs="+",
        metavar="DEG",
        help="all joint angles in qpos order [deg]",
    )
    pose.add_argument("--key", default=None, help="keyframe name (default: home)")
    size = Number(16, 4096, "px", integer=True)
    view.add_argument("--width", type=size, default=640, help="image width [px]")
    view.add_argument("--height", type=size, default=480, help="image height [px]")
    return view


def add_parser(commands) -> None:
    """Add ``render`` to the subcommands ``commands``."""
    render = commands.add_parser(
        "render",
        help="render a hand pose to PNG",
        description="Render a named camera of a hand at a keyframe or joint angles.",
        parents=[
            sources("model", "spec", model_help="an MJCF file (hand.xml or scene.xml)"),
            _view_options(),
            out_option("PNG file to write", (".png",), required=True),
        ],
    )
    render.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Render the pose and write the PNG."""
    import mujoco
    import numpy as np

    from mjhand.model.mjcf import CAMERAS
    from mjhand.render import render_configuration, write_png
    from mjhand.units import rad_from_deg

    if args.model is None:  # mjhand's own model: its cameras and keyframe are known
        check_name("--camera", args.camera, CAMERAS)
        check_name("--key", "home" if args.key is None else args.key, ("home",))
    model = compile_model(args)
    cameras = [model.camera(i).name for i in range(model.ncam)]
    check_name("--camera", args.camera, cameras)
    if args.qpos is not None:
        if len(args.qpos) != model.nq:
            raise MjhandError(
                f"--qpos: {len(args.qpos)} values given; accepted: {model.nq} joint angles [deg]"
            )
        qpos = rad_from_deg(np.array(args.qpos))
    else:
        key = "home" if args.key is None else args.key
        key_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, key)
        if key_id < 0:
            check_name("--key", key, [model.key(i).name for i in range(model.nkey)])
        qpos = model.key_qpos[key_id]
    image = render_configuration(model, qpos, args.camera, args.width, args.height)
    write_png(image, args.out)
    print(f"wrote {args.out} ({args.width}x{args.height}, camera {args.camera})")
    return EXIT_OK
