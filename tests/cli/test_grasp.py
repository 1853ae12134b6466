"""``mjhand grasp``: a scenario from a file, ``--out`` and ``--renders``, what each writes."""

import json

import pytest

from mjhand import data as shipped
from mjhand.grasp.check import check_grasp
from tests.conftest import one_line, tree


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    """The CLI in-process: (exit status, stdout, stderr), argparse exits included."""
    from mjhand.cli import main

    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def _scenario_file(folder, name: str, **fields) -> str:
    """A copy of the shipped phone scenario as ``folder/<name>.toml``, its ``name`` (and the
    top-level ``fields`` given) changed."""
    lines = []
    for line in shipped.read("grasps", "phone").splitlines():
        key = line.split("=")[0].strip()
        if key == "name":
            line = f'name = "{name}"'
        elif key in fields:
            line = f"{key} = {json.dumps(fields.pop(key))}"
        lines.append(line)
    assert not fields, f"not top-level keys of phone.toml: {fields}"
    path = folder / f"{name}.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return str(path)


def test_a_scenario_from_a_file_runs(hand, tmp_path, capsys):
    """A scenario file is read as the shipped one is and named by its stem: the copy of the
    phone gives the phone's result. Mutation checked: ``is_scenario_file`` false for every
    argument (a file read as a shipped name) refuses it, exit 2."""
    path = _scenario_file(tmp_path, "my_phone")
    status, out, err = _run(["grasp", path, "--no-margin", "--json"], capsys)
    assert status == 0, err
    (result,) = json.loads(out)
    expected = check_grasp(hand, "phone", torque_margin=False).as_dict()
    assert result == {**expected, "object": "my_phone"}


@pytest.mark.parametrize("flag", ["--out", "--renders"])
def test_a_bad_scenario_file_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, flag):
    """Every scenario is read before the first runs: a bad file after a good name is one
    line naming the file, the field, the value and what is accepted, and the ``--out`` or
    ``--renders`` folder is never made. Mutations checked: ``run_grasps`` (``--out``) or
    ``write_grasp_renders`` (``--renders``) reading each scenario only when its turn comes
    writes phone's files first."""
    bad = _scenario_file(tmp_path, "bad", object="cup")
    out = tmp_path / "out"
    status, _, err = _run(["grasp", "phone", bad, "--no-margin", flag, str(out)], capsys)
    assert status == 2, err
    one_line(err)
    assert f"grasp {bad}: object = 'cup': accepted: can, card, " in err
    assert not out.exists()
    status, _, err = _run(["grasp", str(tmp_path / "missing.toml")], capsys)
    assert status == 2 and "no such grasp scenario or file; accepted: can, " in err
    one_line(err)


def test_renders_with_one_name_writes_only_that_name(tmp_path, capsys):
    """``--renders DIR`` draws the scenarios named, not all of them. Mutation checked: the
    names not passed to ``write_grasp_renders`` (as it was) writes all seven's files."""
    status, out, err = _run(["grasp", "table_tennis_ball", "--renders", str(tmp_path)], capsys)
    assert status == 0, err
    assert tree(tmp_path) == {"table_tennis_ball.png", "table_tennis_ball.mp4"}
    assert out == f"wrote 2 files to {tmp_path}\n"


def test_out_writes_each_result_and_its_still(tmp_path, capsys):
    """``--out DIR``: ``<name>.json``, what ``--json`` prints for it, and ``<name>.png``;
    no temporary file left; the line saying so goes to stderr beside ``--json``. Mutation
    checked: ``run_grasps`` not writing the JSON (``--out`` used for the stills alone)."""
    out = tmp_path / "out"
    argv = ["grasp", "phone", "mug", "--no-margin", "--json", "--out", str(out)]
    status, printed, err = _run(argv, capsys)
    assert status == 0, err
    assert tree(out) == {"phone.json", "phone.png", "mug.json", "mug.png"}
    results = json.loads(printed)
    for result in results:
        path = out / f"{result['object']}.json"
        assert json.loads(path.read_text(encoding="utf-8")) == result
    assert err == f"wrote 2 results and 2 stills to {out}\n"


def test_out_that_cannot_be_written_is_one_line_exit_1(tmp_path, capsys):
    """An ``--out`` under a regular file is an environment fault: exit 1, one line naming
    the path."""
    blocker = tmp_path / "file"
    blocker.write_text("x")
    status, _, err = _run(["grasp", "mug", "--no-margin", "--out", str(blocker / "out")], capsys)
    assert status == 1, err
    one_line(err)
    assert f"{blocker} is a file, not a folder" in err
    assert tree(tmp_path) == {"file"}


def test_out_on_a_described_hand(tmp_path, capsys):
    """``--hand`` with ``--out``: the same files, through the hand's own actuators.
    Mutation checked: the ``--hand`` branch not passing ``--out`` on writes nothing."""
    out = tmp_path / "out"
    argv = ["grasp", "phone", "--hand", "child_hand", "--json", "--out", str(out)]
    status, printed, err = _run(argv, capsys)
    assert status == 0, err
    assert tree(out) == {"phone.json", "phone.png"}
    (result,) = json.loads(printed)
    assert json.loads((out / "phone.json").read_text(encoding="utf-8")) == result


def test_out_leaves_no_half_written_result(tmp_path, capsys, monkeypatch):
    """A result whose write fails half-way (a disk full after ten bytes) is not left behind,
    nor its temporary file: exit 1, one line naming the file; the still, written whole
    before it, stays. Mutation checked: ``write_result`` writing onto the path itself leaves
    a ten-byte mug.json."""
    import errno
    import pathlib

    real = pathlib.Path.write_text

    def full_disk(self, text, *args, **kwargs):
        real(self, text[:10], *args, **kwargs)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(pathlib.Path, "write_text", full_disk)
    out = tmp_path / "out"
    status, _, err = _run(["grasp", "mug", "--no-margin", "--out", str(out)], capsys)
    assert status == 1, err
    one_line(err)
    assert f"{out / 'mug.json'}: cannot write: No space left on device" in err
    assert tree(out) == {"mug.png"}
