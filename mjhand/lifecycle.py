"""Process lifecycle: how a run and its workers stop.

In the parent (:func:`signals`): SIGTERM and SIGHUP, what ``timeout``, systemd, a batch
scheduler, a container stop or a closed terminal send, are handled like Ctrl-C. Each raises
:class:`Interrupted` (a :class:`KeyboardInterrupt`) in the main thread, so the same clean-up
runs: the workers are stopped, the journal keeps every result committed and nothing
half-written, temporary files go, and the CLI says one line and exits ``128 + signal``
(130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP).

In each worker (:func:`watch_parent`): a daemon thread polls ``os.getppid()`` and ends the
worker with ``os._exit`` once its parent is gone, whatever killed the parent (SIGKILL
included, which runs no clean-up in the parent at all): the worker is reparented, so its
parent PID changes. Polling is used rather than ``prctl(PR_SET_PDEATHSIG)``: that signal
follows the death of the parent *thread* that forked the worker, not of the process (Dask's
nanny starts workers from its event-loop thread, a process pool may from its manager
thread); it can be set only after the fork, so a parent dying in between is missed; and it
is Linux only. A poll every :data:`POLL_S` costs nothing measurable. Workers also ignore
SIGINT: Ctrl-C reaches the whole foreground process group, and it is the parent that decides
how its workers stop, so they print no traceback of their own.
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from collections.abc import Iterator

POLL_S = 0.5
"""How often a worker checks that its parent is alive [s]."""
ORPHANED = 70
"""A worker's exit status when it ends because its parent died."""
HANDLED = (signal.SIGTERM, signal.SIGHUP)


class Interrupted(KeyboardInterrupt):
    """SIGTERM or SIGHUP arrived: stop as for Ctrl-C."""

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def exit_status(exc: KeyboardInterrupt) -> tuple[int, str]:
    """The exit status and the signal's name of an interrupt."""
    signum = getattr(exc, "signum", signal.SIGINT)
    return 128 + signum, signal.Signals(signum).name


def _raise(signum: int, _frame) -> None:
    # Once: a second SIGTERM must not break the clean-up the first one started.
    for sig in HANDLED:
        signal.signal(sig, signal.SIG_IGN)
    raise Interrupted(signum)


@contextlib.contextmanager
def signals() -> Iterator[None]:
    """SIGTERM and SIGHUP raise :class:`Interrupted` in the block (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {sig: signal.signal(sig, _raise) for sig in HANDLED}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def watch_parent(parent: int) -> None:
    """In a worker: end this process within :data:`POLL_S` of ``parent``'s death."""
    with contextlib.suppress(ValueError):  # not the main thread (a Dask worker's plugin)
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    if os.getppid() != parent:
        os._exit(ORPHANED)
    threading.Thread(target=_watch, args=(parent,), name="mjhand-watchdog", daemon=True).start()


def _watch(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(POLL_S)
    os._exit(ORPHANED)
