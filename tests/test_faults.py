"""Faults never leave a mess or a traceback (issue 14).

Table-driven: every subcommand with every kind of bad flag value, broken input files and
output places that cannot be written; each case checks the exit status, a single stderr line
without "Traceback", and that nothing new is left behind. Then simulations that go unstable.
The other fault tests: a broken journal (tests/search/test_journal.py), a busy folder and
two searches into one folder (test_lock.py), the process lifecycle on real searches
(test_lifecycle.py: SIGTERM, SIGKILL of the parent alone) and the runner (test_runner.py);
the helpers they share are in conftest.py.
"""

import resource
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ENV, one_line, run_cli, tree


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
    return tmp_path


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


def exits_cleanly(place: Path, capsys, argv: list[str], status: int, message: str = "") -> None:
    """``mjhand argv`` exits ``status`` with one stderr line holding ``message`` and leaves
    nothing new in ``place``."""
    before = tree(place)
    got, err = run_cli(argv, capsys)
    assert got == status, err
    one_line(err)
    assert message in err
    assert tree(place) == before


@pytest.mark.parametrize("argv", BAD_FLAGS.values(), ids=BAD_FLAGS.keys())
def test_a_bad_flag_value_exits_2_with_one_line_and_leaves_nothing(place, capsys, argv):
    exits_cleanly(place, capsys, argv, 2)


@pytest.mark.parametrize(("argv", "message"), BAD_FILES.values(), ids=BAD_FILES.keys())
def test_a_broken_input_file_is_named_with_what_is_wrong(place, capsys, argv, message):
    exits_cleanly(place, capsys, argv, 2, message)


@pytest.mark.parametrize(("argv", "message"), UNWRITABLE.values(), ids=UNWRITABLE.keys())
def test_an_output_that_cannot_be_written_exits_1_naming_path_and_reason(
    place, capsys, argv, message
):
    """Mutation: output_errors() in mjhand/io.py re-raising the OSError -> tracebacks."""
    exits_cleanly(place, capsys, argv, 1, message)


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
    one_line(done.stderr)
    assert f"{tmp_path / 'm'}: cannot write: File too large" in done.stderr
    assert list(tmp_path.iterdir()) == []


# -- simulations that go unstable ------------------------------------------------------------


def test_an_unstable_grasp_is_a_failed_check_with_the_reason(hand):
    """A 0.05 s timestep: MuJoCo finds a bad qacc and resets. Mutation: simulate() without
    unstable_reason() -> the check carries on and reports slip of a reset object."""
    from mjhand.grasp import build_scene, load_scenario, simulate

    scene = build_scene(hand, load_scenario("can"), None, True)
    scene.model.opt.timestep = 0.05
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
