"""One run per output folder: an advisory lock on a file in the folder.

``with hold(out):`` takes ``fcntl.flock`` on ``out/.mjhand.lock`` without waiting and writes
the holder's PID into it; a second run into the same folder is refused at once with a
:class:`BusyError` naming that PID. The operating system releases a flock when its holder
dies, even by SIGKILL, so a lock file left by a killed run never blocks the next one. On
release the lock file is removed (and the folders the run created, when it left them
empty), so a run refused for bad input leaves nothing behind.

``hold(out, fresh=True)`` first moves an existing folder aside to ``out.old-N`` (the first
free N), under that folder's lock, and starts in an empty one: how to start afresh from a
journal that cannot be resumed, without deleting anything.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

from mjhand.errors import BusyError
from mjhand.io import output_errors

FILE = ".mjhand.lock"


class _Lock:
    def __init__(self, folder: Path):
        self.folder = folder
        self.path = folder / FILE
        # The folders this run makes, deepest first: removed again if left empty.
        self.created = [p for p in (folder, *folder.parents) if not p.exists()]
        with output_errors(folder):
            folder.mkdir(parents=True, exist_ok=True)
            self.fd = self._acquire()

    def _acquire(self) -> int:
        while True:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = _read_pid(fd)
                os.close(fd)
                self._remove_folder()
                who = f"PID {holder}" if holder else "another process"
                raise BusyError(
                    f"{self.folder}: busy: another mjhand run ({who}) writes into it; accepted: "
                    "wait for it to finish, or another --out"
                ) from None
            # The previous holder may have removed the file between our open and our lock:
            # then we hold a lock on a file nobody else can see, so start again.
            try:
                same = os.path.samestat(os.fstat(fd), os.stat(self.path))
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.write(fd, f"{os.getpid()}\n".encode())
                return fd
            os.close(fd)

    def release(self) -> None:
        # Unlinked while still held: a run waiting on this file sees it gone and retries.
        with contextlib.suppress(OSError):
            self.path.unlink()
        os.close(self.fd)
        self._remove_folder()

    def _remove_folder(self) -> None:
        for folder in self.created:
            try:
                folder.rmdir()  # only when empty
            except OSError:
                return


def _read_pid(fd: int) -> int | None:
    try:
        text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None


@contextlib.contextmanager
def hold(
    folder: str | Path, fresh: bool = False, log: Callable[[str], object] | None = None
) -> Iterator[Path]:
    """Hold ``folder`` for this run; ``fresh``: move what is there aside first, saying so
    through ``log`` (default: a line on stderr)."""
    folder = Path(folder)
    first = _Lock(folder)
    lock: _Lock | None = first
    try:
        if fresh and any(p.name != FILE for p in folder.iterdir()):
            aside = _aside(folder)
            with output_errors(aside):
                folder.rename(aside)
            # The first lock moved with the folder: released there, the fresh folder locked.
            lock = None
            first.folder, first.path, first.created = aside, aside / FILE, []
            try:
                lock = _Lock(folder)
            finally:
                first.release()
            (log or _stderr)(f"moved the previous {folder} aside to {aside}")
        yield folder
    finally:
        if lock is not None:
            lock.release()


def _stderr(line: str) -> None:
    print(line, file=sys.stderr)


def _aside(folder: Path) -> Path:
    n = 1
    while (folder.parent / f"{folder.name}.old-{n}").exists():
        n += 1
    return folder.parent / f"{folder.name}.old-{n}"
