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


def load_spec(path: Path | None):
    """The hand spec at ``path`` (``--spec``), or the built-in child hand when None."""
    from mjhand.spec import default_spec, load_spec

    return default_spec() if path is None else load_spec(path)


def compile_model(args: argparse.Namespace):
    """The MuJoCo model of ``--model`` (an MJCF file), or else of ``--spec``."""
    import mujoco

    from mjhand.errors import ModelError
    from mjhand.model import build_model

    if args.model is None:
        return build_model(load_spec(args.spec)).compile()
    if not args.model.is_file():
        raise ModelError(f"--model {args.model}: no such file")
    try:
        return mujoco.MjModel.from_xml_path(str(args.model))
    except ValueError as exc:
        message = " ".join(str(exc).split())
        raise ModelError(f"--model {args.model}: does not compile: {message}") from None


def check_tolerances(args: argparse.Namespace) -> None:
    """Refuse a ``--tol`` or ``--eps`` (:func:`mjhand.cli.parsers.ik_options`) out of range."""
    if not args.tol > 0 or args.tol > 50:
        raise MjhandError(f"--tol {args.tol}: accepted: > 0 and <= 50 mm")
    if not 0 <= args.eps <= 10:
        raise MjhandError(f"--eps {args.eps}: accepted: 0 .. 10 mm")
