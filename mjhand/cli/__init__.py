"""The ``mjhand`` command: a thin layer over the library.

Each subcommand parses its arguments and calls one library function. Bad input exits with
status 2 and a one-line message naming the field, the value and what is accepted; an
environment fault (an output that cannot be written) with status 1 and a line naming the
path and the reason; SIGINT, SIGTERM and SIGHUP with 128 + the signal (130, 143, 129).

One module per command holds its parser and its handler (:mod:`mjhand.cli.build`,
``render``, ``kapandji``, ``toi``, ``compare``, ``design``, ``place``, ``search``,
``axes`` for ``thumb-axes``, ``grasp``, ``gesture``); the flags several commands share are
declared once, as parent parsers, in :mod:`mjhand.cli.parsers`. Each handler imports the
library when it runs, so that ``mjhand --help`` and a refused second run answer at once.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import mjhand
from mjhand.cli import (
    axes,
    build,
    compare,
    design,
    gesture,
    grasp,
    kapandji,
    place,
    render,
    search,
    toi,
)
from mjhand.cli.common import EXIT_FAILED
from mjhand.cli.parsers import Parser
from mjhand.errors import MjhandError
from mjhand.lifecycle import exit_status, signals

__all__ = ["build_parser", "main"]

DESCRIPTION = (
    "Simulate and validate an anthropomorphic robot hand in MuJoCo: place its fingers, search "
    "its thumb base, build its model, and run the Kapandji test, the TOI, gestures and grasps "
    "on it or on any hand a description maps (docs/cli.md lists every command and flag)."
)
"""What ``mjhand --help`` says first: plain text, no markup."""

# The subcommands, in the order ``mjhand --help`` lists them.
COMMANDS = (build, render, kapandji, toi, compare, design, place, search, axes, grasp, gesture)


def build_parser() -> argparse.ArgumentParser:
    """The ``mjhand`` parser with every subcommand; each sets ``run``, its handler."""
    parser = Parser(prog="mjhand", description=DESCRIPTION)
    parser.add_argument("--version", action="version", version=f"mjhand {mjhand.__version__}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in COMMANDS:
        command.add_parser(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    args = build_parser().parse_args(argv)
    command = " ".join(["mjhand", args.command, *([args.action] if "action" in args else [])])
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
