"""What each flag accepts, checked as the command line is parsed, before any work.

Every flag that takes a value declares one of these as its argparse ``type``: a number in a
range (:class:`Number`), a file or folder that must exist (:class:`InputPath`), a place to
write (:class:`OutputPath`), a name from a known list (:class:`Name`) or a file in its place
(:class:`NameOrFile`), a hand (:class:`HandName`) or a cluster address (:class:`Address`).
A bad value is then argparse's one line, ``mjhand <command>: error: argument --flag:
<value>: <what is wrong>; accepted: <what is>``, exit status 2, before the library is
imported or a model compiled. Each type keeps what it accepts as attributes (``lo``, ``hi``,
``names``...), so that a test can derive bad values for every flag of every command. Light:
no numpy, no mujoco.
"""

from __future__ import annotations

import argparse
import difflib
import math
import re
from collections.abc import Callable, Sequence
from pathlib import Path

from mjhand.config import accepted_range


def _refuse(text: str, why: str) -> argparse.ArgumentTypeError:
    return argparse.ArgumentTypeError(f"{text if text else repr(text)}: {why}")


class Number:
    """A finite number (``integer``: a whole one) in ``lo`` .. ``hi`` [``unit``]."""

    def __init__(
        self,
        lo: float,
        hi: float,
        unit: str = "",
        *,
        integer: bool = False,
        lo_open: bool = False,
        note: str = "",
    ):
        self.lo, self.hi, self.unit = lo, hi, unit
        self.integer, self.lo_open = integer, lo_open
        kind = "a whole number" if integer else "a number"
        self.accepted = f"{kind} {accepted_range(lo, hi, lo_open, unit)}{note}"

    def __call__(self, text: str) -> float | int:
        try:
            value = int(text) if self.integer else float(text)
        except ValueError:
            raise _refuse(
                text,
                f"not {'a whole number' if self.integer else 'a number'}; "
                f"accepted: {self.accepted}",
            ) from None
        if (
            not math.isfinite(value)
            or (value <= self.lo if self.lo_open else value < self.lo)
            or value > self.hi
        ):
            raise _refuse(text, f"out of range; accepted: {self.accepted}")
        return value


class InputPath:
    """A file (``folder``: a folder) that exists, which the command reads."""

    def __init__(self, what: str = "a TOML file", folder: bool = False):
        self.what, self.folder = what, folder

    def __call__(self, text: str) -> Path:
        path = Path(text)
        if not text:
            raise _refuse(text, f"empty; accepted: {self.what}")
        if not path.exists():
            raise _refuse(
                text, f"no such {'folder' if self.folder else 'file'}; accepted: {self.what}"
            )
        if path.is_dir() != self.folder:
            raise _refuse(
                text, f"{'not a folder' if self.folder else 'a folder'}; accepted: {self.what}"
            )
        return path


class OutputPath:
    """A file or folder the command writes: not empty, ending in one of ``suffixes`` when
    they are given. Whether it can be written is found when it is (exit status 1)."""

    def __init__(self, suffixes: Sequence[str] = ()):
        self.suffixes = tuple(suffixes)
        ends = " or ".join(self.suffixes)
        self.what = f"a file name ending in {ends}" if self.suffixes else "a path"

    def __call__(self, text: str) -> Path:
        path = Path(text)
        if not text.strip():
            raise _refuse(text, f"empty; accepted: {self.what}")
        if self.suffixes and path.suffix.lower() not in self.suffixes:
            raise _refuse(text, f"accepted: {self.what}")
        return path


def _unknown(text: str, names: Sequence[str], what: str) -> argparse.ArgumentTypeError:
    close = difflib.get_close_matches(text, names, n=1)
    hint = f" (did you mean {close[0]}?)" if close else ""
    return _refuse(text, f"no such {what}{hint}; accepted: {', '.join(names)}")


class Listed:
    """A value among the names ``names()`` lists (looked up when a value is given): a
    :class:`Name`, or a :class:`NameOrFile` (which may be a file instead)."""

    def __init__(self, what: str, names: Callable[[], Sequence[str]]):
        self.what, self._names = what, names

    @property
    def names(self) -> list[str]:
        return list(self._names())


class Name(Listed):
    """One of the names ``names()`` lists."""

    def __call__(self, text: str) -> str:
        if text not in self.names:
            raise _unknown(text, self.names, self.what)
        return text


class NameOrFile(Listed):
    """One of the names ``names()`` lists (kept a string), or a file that exists (made a
    :class:`~pathlib.Path`, read later by the command): ``file`` says what it holds."""

    def __init__(self, what: str, names: Callable[[], Sequence[str]], file: str):
        super().__init__(what, names)
        self.file = file

    def __call__(self, text: str) -> str | Path:
        if text and text in self.names:
            return text
        path = Path(text)
        if text and path.is_file():
            return path
        if text and path.is_dir():
            raise _refuse(text, f"a folder; accepted: {', '.join(self.names)}, or {self.file}")
        raise _unknown(text, [*self.names, self.file], f"{self.what} or file")


class HandName:
    """A hand: a description file, a model folder holding ``hand.toml``, or a shipped
    hand's name. The file's content is read later, by :func:`mjhand.hand.resolve`."""

    def __call__(self, text: str) -> str:
        from mjhand import data

        path = Path(text)
        if not text:
            raise _refuse(text, "empty; accepted: a hand description or a shipped hand's name")
        if path.is_file() or (path.is_dir() and (path / "hand.toml").is_file()):
            return text
        names = data.names("hands")
        if text in names:
            return text
        if path.is_dir():
            raise _refuse(text, "a folder without hand.toml; accepted: a hand description")
        accepted = [*names, "a .toml file", "a folder with hand.toml"]
        raise _unknown(text, accepted, "file or shipped hand")

    @property
    def names(self) -> list[str]:
        from mjhand import data

        return data.names("hands")


class Address:
    """A dask.distributed scheduler: ``local``, or ``[scheme://]host:port``."""

    PATTERN = r"local|([a-z][a-z0-9+]*://)?[\w.\-\[\]:]+:\d{1,5}"
    what = "local, or a scheduler's address [scheme://]host:port (tcp://host:8786)"

    def __call__(self, text: str) -> str:
        if not re.fullmatch(self.PATTERN, text):
            raise _refuse(text, f"accepted: {self.what}")
        return text
