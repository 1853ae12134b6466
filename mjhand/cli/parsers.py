"""The flags several commands share, each declared once, as argparse parent parsers.

A command lists its parents in the order its help shows the flags: argparse adds a parent's
arguments in the order the parents are given, before the command's own. A flag of the
command's own that sits between shared ones goes into a parent of its own (:func:`parent`),
so that the help keeps its order. Where the help text of a shared flag differs from one
command to another, the factory takes it as an argument.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mjhand.cli.common import EXIT_BAD_INPUT

SPEC_HELP = "hand spec TOML (default: the child hand)"

HAND_HELP = (
    "a hand description TOML (or a model folder holding hand.toml), or a shipped one: "
    "myohand (needs mjhand[human]), child_hand"
)

FRESH_HELP = (
    "start afresh: move an existing --out folder aside to DIR.old-N instead of resuming its journal"
)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``mjhand build: error: ...``."""

    def error(self, message: str):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def parent() -> argparse.ArgumentParser:
    """An empty parent parser: the flags added to it show where it stands in ``parents``."""
    return argparse.ArgumentParser(add_help=False)


def _add_spec(container, help: str) -> None:
    container.add_argument("--spec", type=Path, help=help)


def _add_hand(container, help: str, **kwargs) -> None:
    container.add_argument("--hand", metavar="FILE|NAME", help=help, **kwargs)


def spec_option(help: str = SPEC_HELP) -> argparse.ArgumentParser:
    """``--spec FILE``: the hand spec TOML a command runs on."""
    options = parent()
    _add_spec(options, help)
    return options


def sources(
    *names: str, model_help: str | None = None, hand_help: str = HAND_HELP
) -> argparse.ArgumentParser:
    """Where the hand comes from: ``--spec``, ``--model`` and ``--hand``, one at most.

    ``names`` picks them (``"spec"``, ``"model"``, ``"hand"``) in the order the help shows.
    """
    options = parent()
    group = options.add_mutually_exclusive_group()
    for name in names:
        if name == "spec":
            _add_spec(group, SPEC_HELP)
        elif name == "model":
            group.add_argument("--model", type=Path, help=model_help)
        elif name == "hand":
            _add_hand(group, hand_help)
        else:
            raise ValueError(f"sources: {name!r}; accepted: spec, model, hand")
    return options


def hands_option() -> argparse.ArgumentParser:
    """``--hand FILE|NAME``, repeated: the hands a command compares (at least one)."""
    options = parent()
    _add_hand(options, HAND_HELP, action="append", required=True)
    return options


def out_option(help: str, **kwargs) -> argparse.ArgumentParser:
    """``--out PATH``: the file or folder a command writes (``kwargs``: default, required)."""
    options = parent()
    options.add_argument("--out", type=Path, help=help, **kwargs)
    return options


def json_option(help: str = "print JSON") -> argparse.ArgumentParser:
    """``--json``: print the result as JSON instead of text."""
    options = parent()
    options.add_argument("--json", action="store_true", help=help)
    return options


def ik_options(tol_help: str = "position tolerance [mm]") -> argparse.ArgumentParser:
    """``--tol``, ``--eps`` and ``--seed`` of the Kapandji test's IK.

    The handler checks their range with :func:`mjhand.cli.common.check_tolerances`.
    """
    options = parent()
    options.add_argument("--tol", type=float, default=1.0, help=tol_help)
    options.add_argument("--eps", type=float, default=0.5, help="accepted overlap [mm]")
    options.add_argument("--seed", type=int, default=0, help="seed of the random IK starts")
    return options


def thumb_base_option(help: str) -> argparse.ArgumentParser:
    """``--thumb-base X Y Z THETA``: a thumb base in place of the spec's."""
    options = parent()
    options.add_argument(
        "--thumb-base",
        type=float,
        nargs=4,
        metavar=("X", "Y", "Z", "THETA"),
        help=help,
    )
    return options


def target_option(metavar: str, help: str) -> argparse.ArgumentParser:
    """``--target``, repeatable: only these Kapandji targets (default: all 16)."""
    options = parent()
    options.add_argument("--target", action="append", metavar=metavar, help=help)
    return options


def selection_options(
    metavar: str, all_help: str, help: str | None = None
) -> argparse.ArgumentParser:
    """The names a command runs on (positional, any number) and ``--all``."""
    options = parent()
    options.add_argument("names", nargs="*", metavar=metavar, help=help)
    options.add_argument("--all", action="store_true", help=all_help)
    return options


def size_options(
    length_help: str, breadth_help: str, required: bool = False
) -> argparse.ArgumentParser:
    """``--length MM`` and ``--breadth MM``: the size of the hand to place."""
    options = parent()
    options.add_argument("--length", type=float, required=required, metavar="MM", help=length_help)
    options.add_argument(
        "--breadth", type=float, required=required, metavar="MM", help=breadth_help
    )
    return options


def space_option(help: str) -> argparse.ArgumentParser:
    """``--space FILE``: a thumb-base search space TOML."""
    options = parent()
    options.add_argument("--space", type=Path, help=help)
    return options


def workers_option(help: str) -> argparse.ArgumentParser:
    """``--workers N``: how many local processes run the work."""
    options = parent()
    options.add_argument("--workers", type=int, help=help)
    return options


def fresh_option() -> argparse.ArgumentParser:
    """``--fresh``: move an existing output folder aside instead of resuming it."""
    options = parent()
    options.add_argument("--fresh", action="store_true", help=FRESH_HELP)
    return options
