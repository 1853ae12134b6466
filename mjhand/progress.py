"""Progress a person can follow, on a terminal and in a log file.

- :class:`Progress`: a counted stage. On a terminal, a bar redrawn in place; elsewhere (a log
  file, a pipe), a plain line about every ``EVERY`` seconds. Both show an ETA from the
  measured rate, and end with a line that says how it ended: done in so many seconds, or
  stopped early (:meth:`Progress.stop`, with the reason), never an ETA left standing.
- :class:`Ticker`: a stage without a count: its elapsed time about every ``EVERY`` seconds,
  from a thread, so that no stage longer than a few seconds runs silent.

Both take a ``clock`` (default :func:`time.monotonic`): a test drives them with a fake one.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from typing import TextIO

EVERY = 10.0
"""Seconds between two plain progress lines when the stream is not a terminal."""


def _is_tty(stream: TextIO) -> bool:
    return bool(getattr(stream, "isatty", lambda: False)())


class Progress:
    """``with Progress("search", total) as bar: bar.advance()``."""

    WIDTH = 30

    def __init__(
        self,
        label: str,
        total: int,
        stream: TextIO | None = None,
        *,
        clock: Callable[[], float] = time.monotonic,
        every: float = EVERY,
    ):
        self.total = max(int(total), 0)
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.tty = _is_tty(self.stream)
        self.enabled = self.total > 0
        self.clock, self.every = clock, every
        self.done = 0
        self.reason = ""
        self._began = clock()
        self._drawn = self._began

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        if self.enabled:
            self._write(self._final(), end=True)

    def advance(self, n: int = 1) -> None:
        self.done = min(self.done + n, self.total)
        if not self.enabled:
            return
        now = self.clock()
        if now - self._drawn >= (0.2 if self.tty else self.every):
            self._drawn = now
            self._write(self._line(now))

    def stop(self, reason: str) -> None:
        """The stage ends before its total, for ``reason``: the last line says so."""
        self.reason = reason

    def eta(self, now: float | None = None) -> float:
        """Seconds left at the measured rate (NaN before the first unit is done)."""
        elapsed = (self.clock() if now is None else now) - self._began
        return elapsed / self.done * (self.total - self.done) if self.done else float("nan")

    def _line(self, now: float) -> str:
        elapsed = now - self._began
        text = f"{self.label} {self._count()} {elapsed:.0f} s elapsed, ETA {clock(self.eta(now))}"
        return text

    def _count(self) -> str:
        if self.tty:
            filled = round(self.done / self.total * self.WIDTH)
            bar = "#" * filled + "-" * (self.WIDTH - filled)
            return f"[{bar}] {self.done}/{self.total}"
        return f"{self.done}/{self.total} ({100 * self.done / self.total:.0f} %)"

    def _final(self) -> str:
        elapsed = self.clock() - self._began
        if self.done >= self.total:
            return f"{self.label} {self._count()} done in {elapsed:.0f} s"
        why = f": {self.reason}" if self.reason else ""
        return f"{self.label} {self._count()} stopped after {elapsed:.0f} s{why}"

    def _write(self, text: str, end: bool = False) -> None:
        if self.tty:
            # Clear what a longer line left behind.
            self.stream.write(f"\r{text}\x1b[K" + ("\n" if end else ""))
        else:
            self.stream.write(f"{text}\n")
        self.stream.flush()


class Silent:
    """A progress bar that draws nothing: ``Progress``'s interface for callers given none."""

    def __init__(self, *_, **__):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *_):
        pass

    def advance(self, n: int = 1) -> None:
        pass

    def stop(self, reason: str) -> None:
        pass


class Ticker:
    """``with Ticker("model"):`` writes ``model: 10 s elapsed`` about every ``every`` seconds
    while the block runs (on a terminal, redrawn in place and cleared at the end)."""

    def __init__(
        self,
        label: str,
        stream: TextIO | None = None,
        *,
        clock: Callable[[], float] = time.monotonic,
        every: float = EVERY,
        thread: bool = True,
    ):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.tty = _is_tty(self.stream)
        self.clock, self.every = clock, every
        self._began = self._drawn = clock()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True) if thread else None
        self.drew = False

    def __enter__(self) -> Ticker:
        if self._thread is not None:
            self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        if self.tty and self.drew:
            self.stream.write("\r\x1b[K")
            self.stream.flush()

    def _run(self) -> None:
        while not self._stop.wait(min(1.0, self.every)):
            self.tick()

    def tick(self) -> None:
        """Write the elapsed time if ``every`` seconds passed since the last line."""
        now = self.clock()
        if now - self._drawn < self.every:
            return
        self._drawn = now
        self.drew = True
        text = f"  {self.label}: {now - self._began:.0f} s elapsed"
        self.stream.write(f"\r{text}\x1b[K" if self.tty else f"{text}\n")
        self.stream.flush()


def clock(seconds: float) -> str:
    """``mm:ss``, or ``h:mm:ss`` from an hour on; ``--:--`` for NaN (nothing measured)."""
    if seconds != seconds:  # NaN: nothing done yet
        return "--:--"
    minutes, secs = divmod(round(seconds), 60)
    if minutes >= 60:
        hours, minutes = divmod(minutes, 60)
        return f"{hours}:{minutes:02d}:{secs:02d}"
    return f"{minutes:02d}:{secs:02d}"
