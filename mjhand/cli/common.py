"""What the commands share beyond their flags: exit statuses and reading the hand they run on.

The flags themselves are declared in :mod:`mjhand.cli.parsers`; the library is imported
inside each function, so that ``mjhand --help`` and a refused run stay light.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mjhand.errors import MjhandError

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2


def hand_spec_from_flags(path: Path | None, thumb_base: list[float] | None = None):
    """The hand spec at ``path`` (``--spec``), or the built-in child hand when None, on the
    ``--thumb-base`` given (a base the spec refuses is one line naming the flag)."""
    from mjhand.spec import default_spec, load_hand_spec

    spec = default_spec() if path is None else load_hand_spec(path)
    if thumb_base is None:
        return spec
    try:
        return spec.with_thumb_base(*thumb_base)
    except MjhandError as exc:
        values = " ".join(f"{v:g}" for v in thumb_base)
        raise MjhandError(f"--thumb-base {values}: {exc}") from None


def kapandji_settings(args: argparse.Namespace):
    """The Kapandji test's settings from ``--tol``, ``--eps`` and ``--seed``."""
    from mjhand.metrics.kapandji_results import KapandjiSettings

    return KapandjiSettings(tol_mm=args.tol, eps_mm=args.eps, seed=args.seed)


def compile_model(args: argparse.Namespace):
    """The MuJoCo model of ``--model`` (an MJCF file), or else of ``--spec``."""
    import mujoco

    from mjhand.errors import ModelError
    from mjhand.model import build_model

    if args.model is None:
        return build_model(hand_spec_from_flags(args.spec)).compile()
    if not args.model.is_file():
        raise ModelError(f"--model {args.model}: no such file")
    try:
        return mujoco.MjModel.from_xml_path(str(args.model))
    except ValueError as exc:
        message = " ".join(str(exc).split())
        raise ModelError(f"--model {args.model}: does not compile: {message}") from None
