"""The runner: local workers and Dask give the same search outputs, a Dask worker killed
mid-search loses and repeats nothing, interrupted workers stop at once, started tasks run
while the caller works."""

import os
import signal
import sys
import time

import pytest

from mjhand.runner import Runner
from mjhand.search import VerifyTask, parse_space, run_search, write_search
from tests.conftest import PADS, SMALL_SPACE, run_cli, same_search_outputs
from tests.test_lifecycle import alive


# Dask's LocalCluster is compared with the reference by the worker-kill test below.
@pytest.mark.parametrize(("workers", "scheduler"), [(2, None)])
def test_workers_and_dask_give_the_same_outputs(
    spec, tmp_path, pads_search_dir, workers, scheduler
):
    with Runner(workers, scheduler) as runner:
        result = run_search(spec, parse_space(SMALL_SPACE), runner=runner, **PADS)
    write_search(result, tmp_path)
    assert same_search_outputs(pads_search_dir, tmp_path)


def test_without_dask_the_scheduler_option_says_how_to_install_it(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)
    status, err = run_cli(["search", "--scheduler", "local"], capsys)
    assert status == 2
    assert "pip install 'mjhand[distributed]'" in err and err.count("\n") == 1


def test_a_dask_worker_killed_mid_search_loses_and_repeats_nothing(
    spec, tmp_path, pads_search, pads_search_dir
):
    """SIGKILL one worker of a LocalCluster at a moment the scheduler shows it running a
    verification: Dask runs that task again elsewhere, each verification's result is taken
    exactly once (as many as the reference verified, no base twice, the killed tasks among
    them), and the outputs are those of the uninterrupted run.

    Mutation checked: ``Runner.imap`` yielding each result twice (in its windowed loop)
    fails the "taken once" assertion. The kill waits for the scheduler to show a task on
    that worker (the old fixed 3 s timer could fire between tasks and check nothing).
    """
    import threading

    with Runner(2, scheduler="local") as runner:
        client = runner._client
        pid_of = client.run(os.getpid)
        victim = min(pid_of, key=pid_of.get)
        submitted: dict[str, int] = {}
        submit = runner._submit

        def recording_submit(fn, task):
            future = submit(fn, task)
            if isinstance(task, VerifyTask):
                submitted[future.key] = task.k
            return future

        runner._submit = recording_submit
        taken: list[int] = []
        imap = runner.imap

        def counting_imap(fn, tasks):
            for k, result in imap(fn, tasks):
                taken.append(k)
                yield k, result

        runner.imap = counting_imap
        in_flight: list[str] = []
        stop = threading.Event()

        def kill_when_busy():
            while not stop.is_set():
                running = client.processing(workers=[victim]).get(victim, ())
                if running:
                    in_flight.extend(str(key) for key in running)
                    os.kill(pid_of[victim], signal.SIGKILL)
                    return
                time.sleep(0.02)

        killer = threading.Thread(target=kill_when_busy, daemon=True)
        killer.start()
        try:
            result = run_search(spec, parse_space(SMALL_SPACE), runner=runner, **PADS)
        finally:
            stop.set()
            killer.join()
    assert in_flight, "the search ended before its worker had a task to lose"
    verified = [k for k, r in enumerate(pads_search.rows) if r.status in ("pass", "fail")]
    assert sorted(taken) == sorted(set(taken)) == verified
    assert {submitted[key] for key in in_flight if key in submitted} <= set(taken)
    write_search(result, tmp_path)
    assert same_search_outputs(pads_search_dir, tmp_path)


def test_the_runner_stops_its_workers_at_once_when_interrupted():
    """Leaving the Runner by an exception terminates running tasks instead of waiting for
    them. Mutation: Runner.__exit__ ignoring the exception -> waits 30 s for the tasks."""
    with pytest.raises(KeyboardInterrupt):
        with Runner(2) as runner:
            futures = [runner._submit(time.sleep, 30) for _ in range(2)]
            pids = [p.pid for p in runner._pool._processes.values()]
            time.sleep(1.0)
            began = time.monotonic()
            raise KeyboardInterrupt
    assert time.monotonic() - began < 5
    assert all(f.done() for f in futures)
    assert not any(alive(p) for p in pids)


def test_started_tasks_run_while_the_caller_works():
    """``Runner.start`` submits every task at once (``mjhand design`` runs its grasps beside
    its other stages): two 0.5 s tasks on 2 workers are done by the time the caller has
    worked 3 s, and come back in task order; in process they run when asked. Mutation:
    ``start`` handing a pool lazy handles (nothing submitted) makes the wait 1 s."""
    with Runner(2) as runner:
        handles = runner.start(time.sleep, [0.5, 0.5])
        time.sleep(3.0)
        began = time.monotonic()
        assert [h.result() for h in handles] == [None, None]
        assert time.monotonic() - began < 0.3
        assert [h.result() for h in runner.start(abs, [-3, -1, -2])] == [3, 1, 2]
    with Runner(1) as runner:
        handles = runner.start(abs, [-3, -1])
        assert [h.result() for h in handles] == [3, 1]
