"""``docs/cli.md``: every command's and subcommand's ``--help``, as the parser prints it.

``python -m mjhand.cli.reference > docs/cli.md`` regenerates the page; a test holds the
committed page to the parser, so a flag added or changed without the page fails it.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterator

WIDTH = 100
"""The help's line width: argparse wraps to the terminal's, so the page fixes one."""

HEADER = """# Command reference

Every `mjhand` command and flag, as `mjhand <command> --help` prints it. This page is
generated from the parser (`python -m mjhand.cli.reference > docs/cli.md`); the
[README](../README.md) has the two Quickstart commands and each capability's page its
figures. Exit statuses and error messages: [errors.md](errors.md).
"""


def _parsers(
    parser: argparse.ArgumentParser, words: tuple[str, ...]
) -> Iterator[tuple[tuple[str, ...], argparse.ArgumentParser]]:
    yield words, parser
    for action in parser._actions:  # argparse keeps its subcommands there
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _parsers(sub, (*words, name))


def markdown() -> str:
    """The page: one section a command, its help in a code block."""
    from mjhand.cli import build_parser

    columns = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(WIDTH)
    try:
        out = [HEADER]
        for words, parser in _parsers(build_parser(), ("mjhand",)):
            out += [f"## `{' '.join(words)}`\n", "```", parser.format_help().rstrip(), "```\n"]
    finally:
        if columns is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = columns
    return "\n".join(out)


if __name__ == "__main__":
    print(markdown(), end="")
