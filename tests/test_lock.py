"""The output folder's lock: a busy folder is refused at once naming the holder, ``--fresh``
moves the previous folder aside (issue 14)."""

import subprocess
import sys
import time

import pytest

from mjhand.lock import hold
from tests.conftest import ENV, fake_journal, one_line, run_cli, same_search_outputs
from tests.test_lifecycle import search_argv, start


@pytest.fixture()
def place(tmp_path, monkeypatch):
    """A working folder: outputs by default land here."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_fresh_moves_the_old_folder_aside(place, capsys):
    """--fresh keeps the broken journal, moved to out.old-1. Mutation: hold() ignoring
    ``fresh`` -> the corrupt journal is met again and the run exits with its error."""
    before = fake_journal(place / "out", "corrupt")
    # A space that does not read: bad input found after the move (flags are checked before).
    (place / "broken.toml").write_text("x_mm = 3\n")
    argv = ["search", "--space", "broken.toml", "--out", "out", "--fresh", "--method", "de"]
    status, err = run_cli(argv, capsys)
    assert status == 2 and "broken.toml" in err.splitlines()[-1]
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
        one_line(err)
        assert f"out: busy: another mjhand run (PID {holder.pid})" in err
    finally:
        holder.kill()
        holder.wait()
    # Killed: the OS released its flock; the stale lock file does not block.
    assert (place / "out" / ".mjhand.lock").exists()
    with hold(place / "out"):
        pass
    assert not (place / "out" / ".mjhand.lock").exists()


def test_a_second_search_into_a_busy_folder_is_refused_and_the_first_is_unharmed(
    tmp_path, space_file, pads_search_dir
):
    """The lock's mutation (no LOCK_NB: the second run waits) is checked by the cheaper
    test_a_busy_folder_is_refused_at_once_naming_the_holder."""
    out = tmp_path / "out"
    first = start(space_file, out)
    deadline = time.monotonic() + 60
    while not (out / ".mjhand.lock").exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    began = time.monotonic()
    second = subprocess.run(
        search_argv(space_file, out), env=ENV, capture_output=True, text=True, timeout=30
    )
    assert time.monotonic() - began < 1.0 + 0.5  # + the interpreter's start under load
    assert second.returncode == 2
    one_line(second.stderr)
    assert f"busy: another mjhand run (PID {first.pid})" in second.stderr
    _, err = first.communicate(timeout=300)
    assert first.returncode == 0, err
    assert same_search_outputs(pads_search_dir, out)
