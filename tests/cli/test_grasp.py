"""``mjhand grasp``: a scenario from a file, ``--out`` and ``--renders``, what each writes."""

import json

from mjhand import data as shipped
from mjhand.grasp.check import check_grasp

from conftest import one_line, tree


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


def test_a_bad_scenario_file_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys):
    """Every scenario is read before the first runs: a bad file after a good name is one
    line naming the file, the field, the value and what is accepted, and ``--renders`` is
    never made. Mutation checked: ``write_grasp_renders`` reading each scenario only when
    its turn comes writes phone's files first."""
    bad = _scenario_file(tmp_path, "bad", object="cup")
    out = tmp_path / "out"
    status, _, err = _run(["grasp", "phone", bad, "--renders", str(out)], capsys)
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
