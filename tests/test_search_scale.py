"""The search at scale: local workers and Dask give the same outputs, a killed search
resumes without losing or repeating work, the optimiser is deterministic."""

import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest
from test_search import PADS, SMALL_SPACE

from mjhand.cli import main
from mjhand.runner import Runner
from mjhand.search.grid import parse_space, run_search, write_search
from mjhand.search.journal import FILE as JOURNAL

from conftest import run_cli, same_search_outputs

PADS_ARGS = ["--target", "index_tip", "--target", "middle_tip", "--tol", "2", "--eps", "2"]


@pytest.fixture(scope="module")
def reference(pads_search, pads_search_dir):
    """One worker, in this process, no journal: the uninterrupted reference run."""
    return pads_search_dir, pads_search


# Dask's LocalCluster is compared with the reference by the worker-kill test below.
@pytest.mark.parametrize(("workers", "scheduler"), [(2, None)])
def test_workers_and_dask_give_the_same_outputs(spec, tmp_path, reference, workers, scheduler):
    with Runner(workers, scheduler) as runner:
        result = run_search(spec, parse_space(SMALL_SPACE), runner=runner, **PADS)
    write_search(result, tmp_path)
    assert same_search_outputs(reference[0], tmp_path)


def test_a_killed_search_resumes_with_nothing_lost_or_repeated(tmp_path, space_file, reference):
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "mjhand", "search", "--space", str(space_file)]
    argv += ["--out", str(out), "--workers", "1", *PADS_ARGS]
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    process = subprocess.Popen(argv, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = out / JOURNAL
    deadline = time.monotonic() + 120
    written = 0
    while time.monotonic() < deadline and process.poll() is None:
        if journal.exists():
            try:
                with sqlite3.connect(journal) as db:
                    written = db.execute("SELECT COUNT(*) FROM results").fetchone()[0]
            except sqlite3.OperationalError:
                written = 0
            if written >= 5:
                break
        time.sleep(0.05)
    process.send_signal(signal.SIGKILL)
    process.wait()
    assert written >= 5, "the search ended before it could be killed"
    assert not (out / "best.json").exists()
    done = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert same_search_outputs(reference[0], out)
    with sqlite3.connect(journal) as db:
        computed = db.execute("SELECT COUNT(*) FROM computed").fetchone()[0]
        distinct = db.execute("SELECT COUNT(DISTINCT k) FROM computed").fetchone()[0]
    needed = sum(r.status in ("pass", "fail") for r in reference[1].rows)
    assert computed == distinct == needed


def test_another_search_into_the_same_folder_is_refused(tmp_path, space_file, capsys):
    out = tmp_path / "out"
    base = ["search", "--space", str(space_file), "--out", str(out), "--workers", "1"]
    far = tmp_path / "far.toml"
    far.write_text(SMALL_SPACE.replace("max = 16.0, step = 14.0", "max = -30.0, step = 10.0"))
    assert main(["search", "--space", str(far), "--out", str(out), "--workers", "1"]) == 1
    capsys.readouterr()
    status, err = run_cli([*base, *PADS_ARGS], capsys)
    assert status == 2
    assert err.count("\n") == 1 and "holds a search with another" in err and "space" in err


def test_the_optimiser_is_deterministic_and_writes_the_same_format(tmp_path, space_file, capsys):
    outputs = []
    for k in range(2):
        out = tmp_path / f"de{k}"
        argv = ["search", "--space", str(space_file), "--out", str(out), "--method", "de"]
        argv += ["--generations", "1", "--population", "2", "--workers", "1", *PADS_ARGS]
        assert main(argv) == 0
        capsys.readouterr()
        outputs.append(out)
    assert same_search_outputs(*outputs)
    header = (outputs[0] / "candidates.csv").read_text().splitlines()[0]
    assert header.startswith("x_mm,y_mm,z_mm,theta_deg,status,reached,passed,toi,rsd_percent,kept")


def test_without_dask_the_scheduler_option_says_how_to_install_it(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)
    status, err = run_cli(["search", "--scheduler", "local"], capsys)
    assert status == 2
    assert "pip install 'mjhand[distributed]'" in err and err.count("\n") == 1


def test_a_dask_worker_killed_mid_search_loses_and_repeats_nothing(spec, tmp_path, reference):
    """SIGKILL one worker of a LocalCluster at a moment the scheduler shows it running a
    verification: Dask runs that task again elsewhere, each verification's result is taken
    exactly once (as many as the reference verified, no base twice, the killed tasks among
    them), and the outputs are those of the uninterrupted run.

    Mutation checked: ``Runner.imap`` yielding each result twice (in its windowed loop)
    fails the "taken once" assertion. The kill waits for the scheduler to show a task on
    that worker (the old fixed 3 s timer could fire between tasks and check nothing).
    """
    import threading

    from mjhand.search.grid import VerifyTask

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
    verified = [k for k, r in enumerate(reference[1].rows) if r.status in ("pass", "fail")]
    assert sorted(taken) == sorted(set(taken)) == verified
    assert {submitted[key] for key in in_flight if key in submitted} <= set(taken)
    write_search(result, tmp_path)
    assert same_search_outputs(reference[0], tmp_path)


def test_the_optimisers_best_is_within_1_percent_of_the_grids(spec, reference):
    """Differential evolution over the small space's box, on the pads test, finds a base
    whose TOI is at least 99 % of the grid's best (it may beat it: the box is continuous)
    and that passes the test; and it optimises: its last generation's passing bases have a
    higher mean TOI than its first's (random) ones.

    Mutation checked: the optimiser minimising +TOI for feasible bases (the sign of its
    objective flipped) fails the second assertion; the first alone it passes (the grid of
    the small space is coarse, and a random population already comes within 1 %).
    """
    from mjhand.search.optimiser import run_optimiser

    grid = reference[1].best
    population = 5
    result = run_optimiser(
        spec, parse_space(SMALL_SPACE), seed=0, generations=6, population=population, **PADS
    )
    assert result.best is not None and result.best.passed
    assert result.best.toi >= 0.99 * grid.toi, (result.best.base, result.best.toi, grid.toi)
    size = population * 4  # individuals per generation (4 dimensions)

    def mean_toi(rows):
        passing = [r.toi for r in rows if r.passed]
        assert passing, "a generation without a passing base"
        return sum(passing) / len(passing)

    assert mean_toi(result.rows[-size:]) > mean_toi(result.rows[:size])
