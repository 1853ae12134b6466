"""Writing outputs so that nothing is ever left half-written.

Every output goes through :func:`atomic_path` (or stages a folder under
:func:`output_errors`): an operating-system fault on the way (a full disk, a read-only file
system, a path under a regular file, a parent that cannot be made) becomes one
:class:`~mjhand.errors.OutputError` naming the path and the reason, and the temporary file
is removed, so the previous output, or none, is what is left.
"""

from __future__ import annotations

import contextlib
import os
import sqlite3
import tempfile
from collections.abc import Iterator
from pathlib import Path

from mjhand.errors import OutputError


@contextlib.contextmanager
def output_errors(path: str | Path) -> Iterator[None]:
    """Turn an OS fault in the block into an :class:`OutputError` naming ``path``.

    One raised by an inner block (a file staged in a temporary folder) is named again by
    ``path``, the output the user asked for, keeping its reason.
    """
    try:
        yield
    except OutputError as exc:
        raise OutputError(f"{path}: cannot write: {exc.reason}", exc.reason) from None
    except OSError as exc:
        reason = describe(exc, path)
        raise OutputError(f"{path}: cannot write: {reason}", reason) from None
    except sqlite3.OperationalError as exc:  # SQLite's own I/O faults: "disk is full", ...
        raise OutputError(f"{path}: cannot write: {exc}", str(exc)) from None


def describe(exc: OSError, path: str | Path | None) -> str:
    """The OS reason; the part of ``path`` it concerns when that is a parent folder."""
    reason = exc.strerror or str(exc)
    if path is None or exc.filename is None:
        return reason
    path, where = Path(path), Path(exc.filename)
    if isinstance(exc, FileExistsError | NotADirectoryError):
        for parent in path.parents:
            if parent.exists() and not parent.is_dir():
                return f"{parent} is a file, not a folder"
    if where != path and where in path.parents:
        return f"{reason} ({where})"
    return reason


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside ``path``, renamed onto it when the block succeeds.

    The temporary file is removed if the block raises, or is interrupted. An OS fault
    (writing included) raises :class:`OutputError`.
    """
    path = Path(path)
    with output_errors(path):
        path.parent.mkdir(parents=True, exist_ok=True)
        # The temporary name keeps the suffix: writers such as ffmpeg pick the format from it.
        fd, tmp = tempfile.mkstemp(
            dir=path.parent, prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}"
        )
        os.close(fd)
        tmp_path = Path(tmp)
        try:
            yield tmp_path
            # mkstemp makes the file private; give it the permissions a plain open() would.
            os.chmod(tmp_path, 0o666 & ~umask())
            os.replace(tmp_path, path)
        finally:
            tmp_path.unlink(missing_ok=True)


def umask() -> int:
    """The process's file-creation mask (read without changing it)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask
