"""Where the search's Kapandji verifications run: in-process, on local cores, or on Dask.

A :class:`Runner` maps a picklable function over tasks and yields the results in task
order, keeping at most a window of tasks in flight, so a consumer that stops early (the
fast path stops once it has its best bases) wastes at most a window. Each task's result
depends only on the task, never on which worker ran it or when, so every runner gives the
same results.

- ``Runner(1)``: in this process.
- ``Runner(n)``: a pool of ``n`` local processes (spawned: a fresh interpreter each).
- ``Runner(scheduler="tcp://host:8786")``: an existing ``dask.distributed`` cluster; its
  workers need mjhand installed. ``scheduler="local"`` starts a ``LocalCluster`` of
  ``workers`` processes. A task whose worker dies is run again by Dask elsewhere; its
  result is taken once.

The local workers and a LocalCluster's end by themselves when this process dies, however
it dies (:func:`mjhand.lifecycle.watch_parent`); leaving the ``with`` block by an exception
(Ctrl-C, SIGTERM) stops them at once instead of letting running tasks finish.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from typing import TYPE_CHECKING, Any

from mjhand.errors import MjhandError
from mjhand.lifecycle import watch_parent

if TYPE_CHECKING:
    # Dask is optional (the distributed extra): imported where a scheduler is asked for.
    from distributed import Client, LocalCluster

INSTALL_DASK = "pip install 'mjhand[distributed]'"


class Done:
    """A task whose result is already known (e.g. read back from a journal): passed through
    in its place in the order, never submitted."""

    def __init__(self, value: Any):
        self.value = value

    def result(self) -> Any:
        return self.value

    def cancel(self) -> bool:
        return False


def local_cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


class Runner:
    def __init__(self, workers: int | None = None, scheduler: str | None = None):
        if workers is not None and workers < 1:
            raise MjhandError(f"--workers {workers}: accepted: 1 or more")
        self.workers = workers or local_cores()
        self.scheduler = scheduler
        self._pool: ProcessPoolExecutor | None = None
        self._client: Client | None = None
        self._cluster: LocalCluster | None = None
        if scheduler is not None:
            self._connect(scheduler)
        elif self.workers > 1:
            self._pool = ProcessPoolExecutor(
                self.workers,
                mp_context=multiprocessing.get_context("spawn"),
                initializer=watch_parent,
                initargs=(os.getpid(),),
            )

    def _connect(self, scheduler: str) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise MjhandError(f"--scheduler {scheduler}: needs Dask; {INSTALL_DASK}") from None
        logging.getLogger("distributed").setLevel(logging.ERROR)
        if scheduler == "local":
            self._cluster = LocalCluster(
                n_workers=self.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",
                silence_logs=logging.ERROR,
            )
            self._client = Client(self._cluster)
            self._client.register_plugin(_watch_plugin(os.getpid()), name="mjhand-watch-parent")
        else:
            try:
                self._client = Client(scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise MjhandError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
        self.workers = max(len(self._client.scheduler_info().get("workers", {})), 1)

    @property
    def description(self) -> str:
        if self._client is not None:
            where = "a LocalCluster" if self._cluster is not None else self.scheduler
            return f"Dask ({where}, {self.workers} workers)"
        return f"{self.workers} local process{'es' if self.workers > 1 else ''}"

    def imap(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        """``fn(task)`` for each task (a :class:`Done` gives its value), in task order; closing
        the iterator cancels what is still in flight."""
        if self._pool is None and self._client is None:
            for task in tasks:
                yield task.value if isinstance(task, Done) else fn(task)
            return
        window = 2 * self.workers
        pending: deque = deque()
        source = iter(tasks)
        try:
            for task in source:
                pending.append(self._submit(fn, task))
                if len(pending) >= window:
                    yield pending.popleft().result()
            while pending:
                yield pending.popleft().result()
        finally:
            for future in pending:
                future.cancel()

    def start(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> list:
        """Submit every task now, to run while this process does other work; each returned
        handle's ``result()`` waits for its task (``cancel()`` drops it if not begun). In
        this process (``Runner(1)``) a task runs when its result is asked for."""
        if self._pool is None and self._client is None:
            return [task if isinstance(task, Done) else _Later(fn, task) for task in tasks]
        return [self._submit(fn, task) for task in tasks]

    def _submit(self, fn, task):
        if isinstance(task, Done):
            return task
        if self._client is not None:
            return self._client.submit(fn, task, pure=False)
        return self._pool.submit(fn, task)

    def close(self, abort: bool = False) -> None:
        """Stop the workers: after their running tasks, or at once when ``abort``."""
        if self._pool is not None:
            if abort:
                # The executor has no public way to stop running tasks: end its processes.
                for process in list(getattr(self._pool, "_processes", {}).values()):
                    process.terminate()
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, exc_type, *_) -> None:
        self.close(abort=exc_type is not None)


class _Later:
    """A task of the in-process runner, run when its result is first asked for."""

    def __init__(self, fn: Callable[[Any], Any], task: Any):
        self.fn, self.task = fn, task

    def result(self) -> Any:
        if not hasattr(self, "value"):
            self.value = self.fn(self.task)
        return self.value

    def cancel(self) -> bool:
        return True


def _watch_plugin(parent: int):
    """A Dask worker plugin: the LocalCluster's workers (and those the nannies restart) end
    when this process dies. Defined here so that importing mjhand does not import Dask."""
    from distributed import WorkerPlugin

    class WatchParent(WorkerPlugin):
        def setup(self, worker) -> None:
            watch_parent(parent)

    return WatchParent()
