"""The search's journal: a killed search resumes with nothing lost or repeated, another
search into the same folder is refused, a broken journal is refused and never overwritten."""

import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from mjhand.cli import main
from mjhand.search.journal import FILE as JOURNAL
from tests.conftest import (
    PADS_ARGS,
    SMALL_SPACE,
    fake_journal,
    one_line,
    run_cli,
    same_search_outputs,
    tree,
)


def test_a_killed_search_resumes_with_nothing_lost_or_repeated(
    tmp_path, space_file, pads_search, pads_search_dir
):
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
    assert same_search_outputs(pads_search_dir, out)
    with sqlite3.connect(journal) as db:
        computed = db.execute("SELECT COUNT(*) FROM computed").fetchone()[0]
        distinct = db.execute("SELECT COUNT(DISTINCT k) FROM computed").fetchone()[0]
    needed = sum(r.status in ("pass", "fail") for r in pads_search.rows)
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


@pytest.mark.parametrize("kind", ["corrupt", "foreign"])
def test_a_broken_journal_is_refused_and_never_overwritten(
    tmp_path, monkeypatch, space_file, capsys, kind
):
    """Mutation: Journal._open() without the sqlite_master check -> the foreign database
    gets the journal's tables written into it and the search runs."""
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    before = fake_journal(out, kind)
    names = tree(tmp_path)
    status, err = run_cli(
        ["search", "--space", str(space_file), "--out", "out", *PADS_ARGS], capsys
    )
    assert status == 2, err
    one_line(err)
    assert "out/journal.sqlite: not a journal mjhand can resume" in err and "--fresh" in err
    assert (out / "journal.sqlite").read_bytes() == before
    assert tree(tmp_path) == names
