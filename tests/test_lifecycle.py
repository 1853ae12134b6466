"""The process lifecycle on real searches (issue 14): SIGTERM stops the whole process group
and the rerun resumes; workers end by themselves when their parent is killed."""

import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

from tests.conftest import ENV, PADS_ARGS, one_line, same_search_outputs


def search_argv(space: Path, out: Path) -> list[str]:
    """``mjhand search`` of ``space`` into ``out`` on 2 workers, the pads test."""
    argv = [sys.executable, "-m", "mjhand", "search", "--space", str(space), "--out", str(out)]
    return [*argv, "--workers", "2", *PADS_ARGS]


def start(space: Path, out: Path) -> subprocess.Popen:
    """That search started in its own process group."""
    return subprocess.Popen(
        search_argv(space, out),
        env=ENV,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, to look for what is left of it
    )


def busy(process: subprocess.Popen, out: Path, results: int = 2) -> None:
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


def group(pgid: int) -> list[int]:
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


def children(pid: int) -> list[int]:
    return [int(p) for p in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]


def wait_gone(pids, seconds: float) -> float:
    began = time.monotonic()
    while time.monotonic() - began < seconds:
        if not any(Path(f"/proc/{p}").exists() and alive(p) for p in pids):
            return time.monotonic() - began
        time.sleep(0.05)
    raise AssertionError(f"still running after {seconds} s: {pids}")


def alive(pid: int) -> bool:
    """Whether process ``pid`` runs (exists and is no zombie)."""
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
    process = start(space_file, out)
    busy(process, out)
    process.send_signal(signal.SIGTERM)
    began = time.monotonic()
    _, err = process.communicate(timeout=30)
    assert process.returncode == 143
    # Off a terminal the progress bars print their plain lines, each ending with how it
    # ended; then the one line of the interruption, and no traceback.
    *bars, last = err.splitlines()
    one_line(last + "\n")
    assert "interrupted (SIGTERM)" in last
    assert all(" done in " in b or " stopped after " in b or "%" in b for b in bars), err
    assert "Traceback" not in err
    wait_gone([process.pid, *group(process.pid)], 5.0 - (time.monotonic() - began))
    assert group(process.pid) == []
    assert not (out / "best.json").exists() and not (out / ".mjhand.lock").exists()
    (out / "candidates.csv").write_text("x_mm,y_mm,z_mm,theta_deg,status,re")
    with sqlite3.connect(out / "journal.sqlite") as db:
        kept = db.execute("SELECT COUNT(*) FROM results").fetchone()[0]
    assert kept >= 2
    done = subprocess.run(search_argv(space_file, out), env=ENV, capture_output=True, text=True)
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
    process = start(space_file, out)
    busy(process, out, results=1)
    workers = children(process.pid)
    assert len(workers) >= 2
    process.kill()
    process.wait()
    seconds = wait_gone(workers, 10.0)
    print(f"workers gone {seconds:.2f} s after the SIGKILL")
