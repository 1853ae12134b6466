"""The flags several commands share, each declared once, as argparse parent parsers.

A command lists its parents in the order its help shows the flags: argparse adds a parent's
arguments in the order the parents are given, before the command's own. A flag of the
command's own that sits between shared ones goes into a parent of its own (:func:`parent`),
so that the help keeps its order. Where the help text of a shared flag differs from one
command to another, the factory takes it as an argument. What each flag accepts is its
``type`` (:mod:`mjhand.cli.values`), checked as the line is parsed.
"""

from __future__ import annotations

import argparse
import difflib
from collections.abc import Callable
from typing import Any

from mjhand.cli.common import EXIT_BAD_INPUT
from mjhand.cli.values import Address, HandName, InputPath, Name, Number, OutputPath
from mjhand.names import TARGETS
from mjhand.sizes import BREADTH_RANGE_MM, LENGTH_RANGE_MM
from mjhand.spec.types import MAX_LENGTH_MM

SPEC_HELP = "hand spec TOML (default: the child hand)"

HAND_HELP = (
    "a hand description TOML (or a model folder holding hand.toml), or a shipped one: "
    "myohand (needs mjhand[human]), child_hand"
)

FRESH_HELP = (
    "start afresh: move an existing --out folder aside to DIR.old-N instead of resuming its journal"
)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``mjhand build: error: ...``; an unknown flag is
    refused by the command it was given to, with the closest of its flags."""

    def error(self, message: str):
        """Exit with ``EXIT_BAD_INPUT`` and the one line ``<prog>: error: <message>``."""
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")

    def parse_known_args(self, args=None, namespace=None):
        namespace, extras = super().parse_known_args(args, namespace)
        if extras:
            self.error(f"unrecognized arguments: {' '.join(extras)}{self._hint(extras)}")
        return namespace, extras

    def _hint(self, extras: list[str]) -> str:
        flags = [f for a in self._actions for f in a.option_strings if f.startswith("--")]
        for word in extras:
            if word.startswith("-") and not _is_number(word):
                close = difflib.get_close_matches(word.split("=")[0], flags, n=1, cutoff=0.6)
                if close:
                    return f" (did you mean {close[0]}?)"
        return f"; see {self.prog} --help"


def _is_number(word: str) -> bool:
    try:
        float(word)
    except ValueError:
        return False
    return True


def parent() -> argparse.ArgumentParser:
    """An empty parent parser: the flags added to it show where it stands in ``parents``."""
    return argparse.ArgumentParser(add_help=False)


def _add_spec(container, help: str) -> None:
    container.add_argument("--spec", type=InputPath("a hand spec TOML"), help=help)


def _add_hand(container, help: str, **kwargs) -> None:
    container.add_argument("--hand", type=HandName(), metavar="FILE|NAME", help=help, **kwargs)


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
            group.add_argument("--model", type=InputPath("an MJCF file"), help=model_help)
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


def out_option(help: str, suffixes: tuple[str, ...] = (), **kwargs) -> argparse.ArgumentParser:
    """``--out PATH``: the file or folder a command writes, ending in one of ``suffixes``
    when given (``kwargs``: default, required)."""
    options = parent()
    options.add_argument("--out", type=OutputPath(suffixes), help=help, **kwargs)
    return options


def json_option(help: str = "print JSON") -> argparse.ArgumentParser:
    """``--json``: print the result as JSON instead of text."""
    options = parent()
    options.add_argument("--json", action="store_true", help=help)
    return options


TOL = Number(0.0, 50.0, "mm", lo_open=True)
EPS = Number(0.0, 10.0, "mm")
SEED = Number(0, 2**32 - 1, integer=True)


def ik_options(tol_help: str = "position tolerance [mm]") -> argparse.ArgumentParser:
    """``--tol``, ``--eps`` and ``--seed`` of the Kapandji test's IK."""
    options = parent()
    options.add_argument("--tol", type=TOL, default=1.0, help=tol_help)
    options.add_argument("--eps", type=EPS, default=0.5, help="accepted overlap [mm]")
    options.add_argument("--seed", type=SEED, default=0, help="seed of the random IK starts")
    return options


def thumb_base_option(help: str) -> argparse.ArgumentParser:
    """``--thumb-base X Y Z THETA``: a thumb base in place of the spec's (THETA's own range,
    -180 .. 180 deg, is the spec's to check: :meth:`mjhand.spec.HandSpec.with_thumb_base`)."""
    options = parent()
    options.add_argument(
        "--thumb-base",
        type=Number(-MAX_LENGTH_MM, MAX_LENGTH_MM, "mm or deg"),
        nargs=4,
        metavar=("X", "Y", "Z", "THETA"),
        help=help,
    )
    return options


def target_option(metavar: str, help: str) -> argparse.ArgumentParser:
    """``--target``, repeatable: only these Kapandji targets (default: all 16)."""
    options = parent()
    options.add_argument(
        "--target",
        type=Name("Kapandji target", lambda: TARGETS),
        action="append",
        metavar=metavar,
        help=help,
    )
    return options


def selection_options(
    metavar: str,
    all_help: str,
    help: str | None = None,
    type: Callable[[str], Any] | None = None,
) -> argparse.ArgumentParser:
    """The names a command runs on (positional, any number; ``type`` checks each) and
    ``--all``."""
    options = parent()
    if type is None:  # left as given (argparse's default, which its stubs do not admit)
        options.add_argument("names", nargs="*", metavar=metavar, help=help)
    else:
        options.add_argument("names", nargs="*", type=type, metavar=metavar, help=help)
    options.add_argument("--all", action="store_true", help=all_help)
    return options


def size_options(
    length_help: str, breadth_help: str, required: bool = False
) -> argparse.ArgumentParser:
    """``--length MM`` and ``--breadth MM``: the size of the hand to place."""
    length = Number(*LENGTH_RANGE_MM, "mm", note=" (wrist to middle fingertip)")
    breadth = Number(*BREADTH_RANGE_MM, "mm", note=" (across the MCP joints)")
    options = parent()
    options.add_argument("--length", type=length, required=required, metavar="MM", help=length_help)
    options.add_argument(
        "--breadth", type=breadth, required=required, metavar="MM", help=breadth_help
    )
    return options


def space_option(help: str) -> argparse.ArgumentParser:
    """``--space FILE``: a thumb-base search space TOML."""
    options = parent()
    options.add_argument("--space", type=InputPath("a search space TOML"), help=help)
    return options


def workers_option(help: str) -> argparse.ArgumentParser:
    """``--workers N``: how many local processes run the work."""
    options = parent()
    options.add_argument("--workers", type=Number(1, 1024, integer=True), help=help)
    return options


def scheduler_option() -> argparse.ArgumentParser:
    """``--scheduler ADDRESS``: run the work on a dask.distributed cluster."""
    options = parent()
    options.add_argument(
        "--scheduler",
        type=Address(),
        metavar="ADDRESS",
        help="run on a dask.distributed cluster (tcp://host:8786), or 'local' for a "
        "LocalCluster of --workers processes",
    )
    return options


def fresh_option() -> argparse.ArgumentParser:
    """``--fresh``: move an existing output folder aside instead of resuming it."""
    options = parent()
    options.add_argument("--fresh", action="store_true", help=FRESH_HELP)
    return options
