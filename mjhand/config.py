"""One TOML reader for every data file mjhand reads (specs, spaces, links, hand
descriptions, grasp scenarios, gestures).

:func:`read_text` gets a file's text with one-line errors (missing, too large, binary, not
UTF-8); :class:`Reader` parses it and validates the tree field by field. Every error is one
line, ``<what> <source>: <field path> = <value>: <what is wrong>; accepted: <what is>``,
raised as the reader's own :class:`~mjhand.errors.MjhandError` subclass. A file format
subclasses :class:`Reader`, names itself (``what``, ``error``) and adds its sections.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from typing import Any

from mjhand.errors import MjhandError

MAX_TEXT_BYTES = 1_000_000
"""The largest data file (spec, space, gesture) read: these are a few kB; anything near this
is not one, and parsing it would take minutes."""


def read_text(path: str | Path, what: str, error: type[MjhandError]) -> str:
    """The UTF-8 text of a data file, or ``error`` with one line naming ``what`` it is and
    what is wrong: missing, unreadable, too large, binary, not UTF-8."""
    path = Path(path)
    try:
        with path.open("rb") as f:
            data = f.read(MAX_TEXT_BYTES + 1)
    except FileNotFoundError:
        raise error(f"{what} {path}: no such file") from None
    except IsADirectoryError:
        raise error(f"{what} {path}: a folder; accepted: a TOML file") from None
    except OSError as exc:
        raise error(f"{what} {path}: cannot be read ({exc.strerror or exc})") from None
    if len(data) > MAX_TEXT_BYTES:
        raise error(
            f"{what} {path}: more than {MAX_TEXT_BYTES // 1000} kB; accepted: a TOML file "
            f"of at most {MAX_TEXT_BYTES // 1000} kB"
        )
    if not data.strip():
        raise error(f"{what} {path}: an empty file; accepted: a TOML file")
    if b"\0" in data:
        raise error(f"{what} {path}: a binary file (NUL bytes); accepted: a UTF-8 TOML file")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(
            f"{what} {path}: not UTF-8 (byte 0x{data[exc.start]:02x} at offset {exc.start}); "
            "accepted: a UTF-8 TOML file"
        ) from None


def accepted_range(
    lo: float | None, hi: float | None, lo_open: bool = False, unit: str = ""
) -> str:
    """A number's accepted range in words: ``>= 0 and <= 10 mm``, ``finite > 0``..."""
    unit = f" {unit}" if unit else ""
    if lo is not None and hi is not None:
        return f"{'>' if lo_open else '>='} {lo:g} and <= {hi:g}{unit}"
    if lo is not None:
        return f"finite {'>' if lo_open else '>='} {lo:g}{unit}"
    if hi is not None:
        return f"finite <= {hi:g}{unit}"
    return f"a finite number{unit}"


def join(path: str, key: str) -> str:
    """The field path of ``key`` inside ``path`` (``""`` is the top level)."""
    return f"{path}.{key}" if path else key


class Reader:
    """Validates a parsed TOML tree, naming each field by its path.

    Subclasses set ``what`` (the kind of file, first word of every message) and ``error``
    (the exception raised) and add the methods for their own sections.
    """

    what = "file"
    error: type[MjhandError] = MjhandError

    def __init__(self, source: str):
        self.source = source

    def fail(self, path: str, message: str) -> MjhandError:
        return self.error(f"{self.what} {self.source}: {path}{message}")

    def loads(self, text: str) -> dict:
        """The parsed TOML ``text``, or one line saying where it is not TOML."""
        try:
            return tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise self.error(f"{self.what} {self.source}: not valid TOML: {exc}") from None

    def table(self, value: Any, path: str, required: tuple, optional: tuple = ()) -> dict:
        if not isinstance(value, dict):
            raise self.fail(path, f" = {value!r}: expected a table")
        accepted = required + optional
        for key in value:
            if key not in accepted:
                raise self.fail(join(path, key), f": unknown key; accepted: {', '.join(accepted)}")
        for key in required:
            if key not in value:
                raise self.fail(join(path, key), f": missing; required: {', '.join(required)}")
        return value

    def number(
        self,
        value: Any,
        path: str,
        lo: float | None = None,
        hi: float | None = None,
        *,
        lo_open: bool = False,
        unit: str = "",
    ) -> float:
        accepted = accepted_range(lo, hi, lo_open, unit)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(path, f" = {value!r}: expected a number; accepted: {accepted}")
        value = float(value)
        if (
            not math.isfinite(value)
            or (lo is not None and (value <= lo if lo_open else value < lo))
            or (hi is not None and value > hi)
        ):
            raise self.fail(path, f" = {value!r}: out of range; accepted: {accepted}")
        return value

    def string(self, value: Any, path: str, pattern: str | None = None) -> str:
        if not isinstance(value, str):
            raise self.fail(path, f" = {value!r}: expected a string")
        if pattern is not None and not re.fullmatch(pattern, value):
            raise self.fail(path, f" = {value!r}: accepted: strings matching {pattern}")
        return value

    def choice(self, value: Any, path: str, accepted: tuple[str, ...]) -> str:
        """``value`` if it is one of the strings ``accepted``."""
        if not isinstance(value, str) or value not in accepted:
            raise self.fail(path, f" = {value!r}: accepted: {', '.join(accepted)}")
        return value

    def vector(self, value: Any, path: str, size: int, bound: float, unit: str) -> tuple:
        if not isinstance(value, list) or len(value) != size:
            raise self.fail(path, f" = {value!r}: expected a list of {size} numbers ({unit})")
        return tuple(
            self.number(v, f"{path}[{i}]", -bound, bound, unit=unit) for i, v in enumerate(value)
        )
