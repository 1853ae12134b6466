"""Faults never leave a mess or a traceback (issue 14).

Table-driven: every subcommand with every kind of bad flag value, broken input files, output
places that cannot be written, a broken journal and a busy folder; each case checks the exit
status, a single stderr line without "Traceback", and that nothing new is left behind. Then
the process lifecycle on real searches: SIGTERM, SIGKILL of the parent alone, two searches
into one folder.
"""

import os
import resource
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import SMALL_SPACE, run_cli, same_search_outputs

PADS_ARGS = ["--target", "index_tip", "--target", "middle_tip", "--tol", "2", "--eps", "2"]
ENV = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}


@pytest.fixture()
def place(tmp_path, monkeypatch):
    """A working folder holding the broken inputs; outputs by default land here too."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("a regular file\n")
    (tmp_path / "latin1.toml").write_bytes('name = "h\xe4nd"\n'.encode("latin-1"))
    (tmp_path / "binary.toml").write_bytes(b"\x7fELF\x02\x01\x01\x00\x00\x00" * 8)
    (tmp_path / "empty.toml").write_bytes(b"")
    with open(tmp_path / "huge.toml", "wb") as f:
        f.truncate(100_000_000)  # 100 MB, sparse
    library = tmp_path / "library"
    library.mkdir()
    (library / "wave.toml").write_bytes('name = "w\xe4ve"\n'.encode("latin-1"))
    (tmp_path / "space.toml").write_text(SMALL_SPACE)
    return tmp_path


def _tree(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def _one_line(err: str) -> None:
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert "Traceback" not in err, err


NAN16 = ["nan"] * 16
BAD_FLAGS = {
    # every subcommand x every kind of bad value: NaN, inf, negative, empty, count, type
    "build: spec not UTF-8": ["build", "--spec", "latin1.toml"],
    "render: NaN qpos": ["render", "--qpos", *NAN16, "--out", "x.png"],
    "render: wrong count": ["render", "--qpos", "1", "2", "--out", "x.png"],
    "render: negative width": ["render", "--width", "-5", "--out", "x.png"],
    "render: wrong type": ["render", "--width", "wide", "--out", "x.png"],
    "render: wrong suffix": ["render", "--out", "x.jpg"],
    "kapandji: NaN tol": ["kapandji", "--tol", "nan"],
    "kapandji: inf tol": ["kapandji", "--tol", "inf"],
    "kapandji: negative eps": ["kapandji", "--eps", "-1"],
    "kapandji: wrong count": ["kapandji", "--thumb-base", "1", "2", "3"],
    "kapandji: NaN base": ["kapandji", "--thumb-base", "nan", "0", "0", "0"],
    "kapandji: empty target": ["kapandji", "--target", ""],
    "kapandji: wrong type": ["kapandji", "--seed", "x"],
    "toi: NaN cell": ["toi", "--cell", "nan"],
    "toi: inf base": ["toi", "--thumb-base", "inf", "0", "0", "0"],
    "toi: negative cell": ["toi", "--cell", "-1"],
    "design: negative budget": ["design", "--budget", "-1"],
    "design: zero workers": ["design", "--workers", "0"],
    "design: NaN length": ["design", "--length", "nan", "--breadth", "50"],
    "design: inf length": ["design", "--length", "inf", "--breadth", "50"],
    "design: wrong count": ["design", "--length", "120"],
    "design: wrong type": ["design", "--workers", "x"],
    "place: NaN length": ["place", "--length", "nan", "--breadth", "50"],
    "place: negative length": ["place", "--length", "-1", "--breadth", "50"],
    "place: empty breadth": ["place", "--length", "120", "--breadth", ""],
    "search: NaN tol": ["search", "--tol", "nan"],
    "search: inf tol": ["search", "--tol", "inf"],
    "search: negative workers": ["search", "--workers", "-1"],
    "search: zero generations": ["search", "--method", "de", "--generations", "0"],
    "search: bad target": ["search", "--target", "thumb_tip"],
    "search: wrong type": ["search", "--seed", "1.5"],
    "grasp: NaN force": ["grasp", "--force-scale", "nan"],
    "grasp: inf force": ["grasp", "--force-scale", "inf"],
    "grasp: negative friction": ["grasp", "--friction", "-1"],
    "grasp: no such scenario": ["grasp", "bottle"],
    "gesture list: bad spec": ["gesture", "--spec", "binary.toml", "list"],
    "gesture check: no name": ["gesture", "check"],
    "gesture render: one file for all": ["gesture", "render", "--all", "--out", "x.png"],
    "gesture play: wrong suffix": ["gesture", "play", "greeting", "--out", "x.txt"],
}
BAD_FILES = {
    # broken inputs: each named, with what is wrong
    "spec binary": (["build", "--spec", "binary.toml"], "binary.toml: a binary file"),
    "spec empty": (["kapandji", "--spec", "empty.toml"], "empty.toml: an empty file"),
    "spec 100 MB": (["toi", "--spec", "huge.toml"], "huge.toml: more than 1000 kB"),
    "spec not UTF-8": (["design", "--spec", "latin1.toml"], "latin1.toml: not UTF-8"),
    "space 100 MB": (["search", "--space", "huge.toml"], "huge.toml: more than 1000 kB"),
    "space empty": (["design", "--space", "empty.toml"], "empty.toml: an empty file"),
    "gesture not UTF-8": (["gesture", "--library", "library", "list"], "wave.toml: not UTF-8"),
    "spec folder": (["render", "--spec", "library", "--out", "x.png"], "library: a folder"),
}
UNWRITABLE = {
    # output faults: an environment fault, exit 1, the path and the OS reason named
    "under a file": (["build", "--out", "afile/m"], "afile/m: cannot write: afile is a file"),
    "deeper under a file": (
        ["render", "--out", "afile/a/b.png"],
        "afile/a/b.png: cannot write: afile is a file",
    ),
    "missing parent": (["build", "--out", "/proc/m"], "/proc/m: cannot write: No such file"),
    "read-only place": (
        ["place", "--length", "120", "--breadth", "50", "--out", "/sys/p.toml"],
        "/sys/p.toml: cannot write:",
    ),
    "search under a file": (["search", "--out", "afile/s"], "afile/s: cannot write: afile is"),
    "design under a file": (["design", "--out", "afile/d"], "afile/d: cannot write: afile is"),
    "gesture under a file": (
        ["gesture", "render", "ok", "--out", "afile/f.png"],
        "afile/f.png: cannot write: afile is a file",
    ),
}


@pytest.mark.parametrize("argv", BAD_FLAGS.values(), ids=BAD_FLAGS.keys())
def test_a_bad_flag_value_exits_2_with_one_line_and_leaves_nothing(place, capsys, argv):
    before = _tree(place)
    status, err = run_cli(argv, capsys)
    assert status == 2, err
    _one_line(err)
    assert _tree(place) == before


@pytest.mark.parametrize(("argv", "message"), BAD_FILES.values(), ids=BAD_FILES.keys())
def test_a_broken_input_file_is_named_with_what_is_wrong(place, capsys, argv, message):
    before = _tree(place)
    status, err = run_cli(argv, capsys)
    assert status == 2, err
    _one_line(err)
    assert message in err
    assert _tree(place) == before


@pytest.mark.parametrize(("argv", "message"), UNWRITABLE.values(), ids=UNWRITABLE.keys())
def test_an_output_that_cannot_be_written_exits_1_naming_path_and_reason(
    place, capsys, argv, message
):
    """Mutation: output_errors() in mjhand/io.py re-raising the OSError -> tracebacks."""
    before = _tree(place)
    status, err = run_cli(argv, capsys)
    assert status == 1, err
    _one_line(err)
    assert message in err
    assert _tree(place) == before


def test_a_full_disk_exits_1_and_leaves_nothing_half_written(tmp_path):
    """RLIMIT_FSIZE of 50 kB: hand.png does not fit. Mutation: build_model_dir() without
    output_errors -> the issue's OSError traceback, exit 1 by Python but two dozen lines."""

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (50_000, 50_000))

    argv = [sys.executable, "-m", "mjhand", "build", "--out", str(tmp_path / "m")]
    done = subprocess.run(
        argv, env=ENV, capture_output=True, text=True, preexec_fn=limit, timeout=120
    )
    assert done.returncode == 1, done.stderr
    _one_line(done.stderr)
    assert f"{tmp_path / 'm'}: cannot write: File too large" in done.stderr
    assert list(tmp_path.iterdir()) == []


def _fake_journal(folder: Path, kind: str) -> bytes:
    folder.mkdir()
    path = folder / "journal.sqlite"
    if kind == "corrupt":
        path.write_bytes(b"SQLite format 3\x00" + bytes(range(256)) * 16)
    elif kind == "foreign":
        with sqlite3.connect(path) as db:
            db.execute("CREATE TABLE photos (id INTEGER PRIMARY KEY, name TEXT)")
            db.execute("INSERT INTO photos VALUES (1, 'holiday.jpg')")
        sqlite3.connect(path).close()
    return path.read_bytes()


@pytest.mark.parametrize("kind", ["corrupt", "foreign"])
def test_a_broken_journal_is_refused_and_never_overwritten(place, capsys, kind):
    """Mutation: Journal._open() without the sqlite_master check -> the foreign database
    gets the journal's tables written into it and the search runs."""
    out = place / "out"
    before = _fake_journal(out, kind)
    names = _tree(place)
    status, err = run_cli(["search", "--space", "space.toml", "--out", "out", *PADS_ARGS], capsys)
    assert status == 2, err
    _one_line(err)
    assert "out/journal.sqlite: not a journal mjhand can resume" in err and "--fresh" in err
    assert (out / "journal.sqlite").read_bytes() == before
    assert _tree(place) == names


def test_fresh_moves_the_old_folder_aside(place, capsys):
    """--fresh keeps the broken journal, moved to out.old-1. Mutation: hold() ignoring
    ``fresh`` -> the corrupt journal is met again and the run exits with its error."""
    before = _fake_journal(place / "out", "corrupt")
    argv = ["search", "--space", "space.toml", "--out", "out", "--fresh", "--method", "de"]
    status, err = run_cli([*argv, "--generations", "0"], capsys)  # bad input after the move
    assert status == 2 and "generations 0" in err.splitlines()[-1]
    assert "moved the previous out aside to out.old-1" in err
    assert (place / "out.old-1" / "journal.sqlite").read_bytes() == before
    assert not (place / "out").exists() and not (place / "out.old-1" / ".mjhand.lock").exists()


def test_a_busy_folder_is_refused_at_once_naming_the_holder(place, capsys):
    """Mutation: LOCK_NB dropped from the flock -> the second run waits instead."""
    holder = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "import sys, time; from mjhand.lock import hold\n"
            "with hold('out'):\n print('held', flush=True); time.sleep(60)",
        ],
        stdout=subprocess.PIPE,
        text=True,
        env=ENV,
    )
    try:
        assert holder.stdout.readline() == "held\n"
        began = time.monotonic()
        status, err = run_cli(["search", "--out", "out"], capsys)
        assert time.monotonic() - began < 1.0
        assert status == 2
        _one_line(err)
        assert f"out: busy: another mjhand run (PID {holder.pid})" in err
    finally:
        holder.kill()
        holder.wait()
    # Killed: the OS released its flock; the stale lock file does not block.
    assert (place / "out" / ".mjhand.lock").exists()
    from mjhand.lock import hold

    with hold(place / "out"):
        pass
    assert not (place / "out" / ".mjhand.lock").exists()


# -- simulations that go unstable ------------------------------------------------------------


def test_an_unstable_grasp_is_a_failed_check_with_the_reason(hand):
    """A 0.1 s timestep: MuJoCo finds a bad qacc and resets. Mutation: simulate() without
    unstable_reason() -> the check carries on and reports slip of a reset object."""
    from mjhand.grasp import build_scene, load_scenario, simulate

    scene = build_scene(hand, load_scenario("can"), None, True)
    scene.model.opt.timestep = 0.1
    result = simulate(scene)
    assert not result.passed
    assert result.failure.startswith("MuJoCo warning mjWARN_BADQACC at t = ")


def test_an_unstable_gesture_is_a_failed_check_with_the_reason(hand):
    """A 0.1 s timestep fails the dynamic check; an exploding actuator (a negative, huge
    damping) drives qacc to NaN, which MuJoCo resets: the check says the simulation went
    unstable. Mutation: _dynamic() with unstable_reason() replaced by None -> the failure
    reads 'ends ... deg from its target', judged on the data MuJoCo reset."""
    from mjhand.gestures import GestureSolver, load_library

    model = hand.compile(scene=False)
    model.opt.timestep = 0.1
    solver = GestureSolver(model)
    gestures, _ = load_library(model)
    check = solver.check(gestures["ok"])
    assert not check.reachable and any("dynamic:" in f for f in check.failures)
    model.opt.timestep = 0.002
    model.dof_damping[:] = -1e9
    check = solver.check(gestures["ok"])
    assert not check.reachable
    assert check.dynamic["unstable"] is not None
    assert any("the simulation went unstable" in f for f in check.failures)


# -- process lifecycle ---------------------------------------------------------------------


def _search_argv(space: Path, out: Path) -> list[str]:
    argv = [sys.executable, "-m", "mjhand", "search", "--space", str(space), "--out", str(out)]
    return [*argv, "--workers", "2", *PADS_ARGS]


def _start(space: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen(
        _search_argv(space, out),
        env=ENV,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, to look for what is left of it
    )


def _busy(process: subprocess.Popen, out: Path, results: int = 2) -> None:
    """Wait until the workers have written ``results`` verifications to the journal."""
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and process.poll() is None:
        try:
            with sqlite3.connect(out / "journal.sqlite") as db:
                if db.execute("SELECT COUNT(*) FROM results").fetchone()[0] >= results:
                    return
        except sqlite3.Error:
            pass
        time.sleep(0.02)
    if process.poll() is not None:
        raise AssertionError(f"the search ended before the signal: {process.stderr.read()!r}")
    raise AssertionError("the search never got busy")


def _group(pgid: int) -> list[int]:
    left = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[2]) == pgid and fields[0] != "Z":
                left.append(int(entry.name))
    return left


def _children(pid: int) -> list[int]:
    return [int(p) for p in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]


def _wait_gone(pids, seconds: float) -> float:
    began = time.monotonic()
    while time.monotonic() - began < seconds:
        if not any(Path(f"/proc/{p}").exists() and _alive(p) for p in pids):
            return time.monotonic() - began
        time.sleep(0.05)
    raise AssertionError(f"still running after {seconds} s: {pids}")


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def test_sigterm_stops_the_whole_group_and_the_rerun_resumes(tmp_path, space_file, pads_search_dir):
    """SIGTERM to the parent of ``search --workers 2``: exit 143, one line, no process of
    its group left within 5 s; a truncated candidates.csv left in the folder is rewritten
    whole by the rerun, which resumes from the journal and matches the lone run.
    Mutation: cli.main() without signals() -> SIGTERM kills the parent at once and the two
    workers go on (until their parent-death watchdog ends them, which takes more than the
    test's first check of the exit status: -15, not 143)."""
    out = tmp_path / "out"
    process = _start(space_file, out)
    _busy(process, out)
    process.send_signal(signal.SIGTERM)
    began = time.monotonic()
    _, err = process.communicate(timeout=30)
    assert process.returncode == 143
    _one_line(err)
    assert "interrupted (SIGTERM)" in err
    _wait_gone([process.pid, *_group(process.pid)], 5.0 - (time.monotonic() - began))
    assert _group(process.pid) == []
    assert not (out / "best.json").exists() and not (out / ".mjhand.lock").exists()
    (out / "candidates.csv").write_text("x_mm,y_mm,z_mm,theta_deg,status,re")
    with sqlite3.connect(out / "journal.sqlite") as db:
        kept = db.execute("SELECT COUNT(*) FROM results").fetchone()[0]
    assert kept >= 2
    done = subprocess.run(_search_argv(space_file, out), env=ENV, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert same_search_outputs(pads_search_dir, out)
    with sqlite3.connect(out / "journal.sqlite") as db:
        computed = db.execute("SELECT COUNT(*) FROM computed").fetchone()[0]
        distinct = db.execute("SELECT COUNT(DISTINCT k) FROM computed").fetchone()[0]
    assert computed == distinct  # resumed: nothing computed twice


def test_workers_end_by_themselves_when_the_parent_is_killed(tmp_path, space_file):
    """SIGKILL to the parent alone: no clean-up runs in it, yet its workers are gone within
    10 s (measured: about 1 s, the watchdog polls every 0.5 s). Mutation: Runner without
    initializer=watch_parent -> the workers go on at full CPU, reparented to init."""
    out = tmp_path / "out"
    process = _start(space_file, out)
    _busy(process, out, results=1)
    workers = _children(process.pid)
    assert len(workers) >= 2
    process.kill()
    process.wait()
    seconds = _wait_gone(workers, 10.0)
    print(f"workers gone {seconds:.2f} s after the SIGKILL")


def test_a_second_search_into_a_busy_folder_is_refused_and_the_first_is_unharmed(
    tmp_path, space_file, pads_search_dir
):
    """The lock's mutation (no LOCK_NB: the second run waits) is checked by the cheaper
    test_a_busy_folder_is_refused_at_once_naming_the_holder."""
    out = tmp_path / "out"
    first = _start(space_file, out)
    deadline = time.monotonic() + 60
    while not (out / ".mjhand.lock").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    began = time.monotonic()
    second = subprocess.run(
        _search_argv(space_file, out), env=ENV, capture_output=True, text=True, timeout=30
    )
    assert time.monotonic() - began < 1.0 + 0.5  # + the interpreter's start under load
    assert second.returncode == 2
    _one_line(second.stderr)
    assert f"busy: another mjhand run (PID {first.pid})" in second.stderr
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    assert same_search_outputs(pads_search_dir, out)


def test_the_runner_stops_its_workers_at_once_when_interrupted():
    """Leaving the Runner by an exception terminates running tasks instead of waiting for
    them. Mutation: Runner.__exit__ ignoring the exception -> waits 30 s for the tasks."""
    from mjhand.runner import Runner

    with pytest.raises(KeyboardInterrupt):
        with Runner(2) as runner:
            futures = [runner._submit(time.sleep, 30) for _ in range(2)]
            pids = [p.pid for p in runner._pool._processes.values()]
            time.sleep(1.0)
            began = time.monotonic()
            raise KeyboardInterrupt
    assert time.monotonic() - began < 5
    assert all(f.done() for f in futures)
    assert not any(_alive(p) for p in pids)


def test_started_tasks_run_while_the_caller_works():
    """``Runner.start`` submits every task at once (``mjhand design`` runs its grasps beside
    its other stages): two 0.5 s tasks on 2 workers are done by the time the caller has
    worked 3 s, and come back in task order; in process they run when asked. Mutation:
    ``start`` handing a pool lazy handles (nothing submitted) makes the wait 1 s."""
    from mjhand.runner import Runner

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
