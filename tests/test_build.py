"""``mjhand build`` and ``mjhand render``; the committed model folder must not drift."""

import json

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest

from mjhand.build import IMAGE_CAMERA, IMAGE_SIZE, build_model_dir
from mjhand.cli import main
from mjhand.render import Renderer
from tests.conftest import REPO, assert_no_drift, run_cli

COMMITTED = REPO / "models" / "child_hand"
TEXT_FILES = ("hand.xml", "scene.xml", "README.md", "spec.toml", "hand.toml")


@pytest.fixture(scope="module")
def fresh_build(tmp_path_factory, spec):
    out, summary = build_model_dir(spec, tmp_path_factory.mktemp("build") / "child_hand")
    return out, summary


def test_committed_model_matches_a_fresh_build(fresh_build, scene_model):
    """The text files are identical; hand.png within a drift that a pose moved by 2 deg at
    one joint exceeds (the control below renders that pose and must be caught).

    Mutation checked: the control's 2 deg thumb_cmc_abd shift (the smallest drift of the
    joints measured) is caught; under the old limit (mean < 1) it passed.
    """
    out, _ = fresh_build
    for name in TEXT_FILES:
        assert (COMMITTED / name).read_text() == (out / name).read_text(), (
            f"models/child_hand/{name} drifted: run `mjhand build --out models/child_hand`"
        )
    committed = iio.imread(COMMITTED / "hand.png")
    drifted = "models/child_hand/hand.png drifted: run `mjhand build --out models/child_hand`"
    assert_no_drift(committed, iio.imread(out / "hand.png"), drifted)
    # Control: the same view with the thumb turned 2 deg about its CMC abduction axis.
    data = mujoco.MjData(scene_model)
    data.qpos[:] = scene_model.key("home").qpos
    data.qpos[scene_model.joint("thumb_cmc_abd").qposadr[0]] += np.radians(2.0)
    mujoco.mj_forward(scene_model, data)
    with Renderer(scene_model, *IMAGE_SIZE) as renderer:
        moved = renderer.render(data, IMAGE_CAMERA)
    with pytest.raises(AssertionError):
        assert_no_drift(committed, moved, "2 deg")


def test_summary(fresh_build):
    _, summary = fresh_build
    assert (summary.dofs, summary.joints, summary.actuators) == (7, 16, 7)
    assert summary.mass_kg < 0.6
    assert 115 < summary.length_mm < 135


def test_model_card_states_the_figures(fresh_build):
    out, summary = fresh_build
    card = (out / "README.md").read_text()
    assert card.splitlines()[0] == "# child_hand"
    assert f"| mass | {summary.mass_kg * 1000:.1f} g |" in card
    for name in ("index_mcp", "thumb_ip", "thumb_curl", "hand.png", "tendon"):
        assert name in card


def test_a_shipped_spec_s_card_carries_its_design_notes_and_another_none(fresh_build, tmp_path):
    """The child hand's card says why its thumb axes stay (mjhand/data/notes/child_hand.md);
    the same hand read from a file is the user's, and its card has no notes of ours."""
    from mjhand import data as shipped
    from mjhand.spec import load_hand_spec

    out, _ = fresh_build
    notes = shipped.read("notes", "child_hand").strip()
    card = (out / "README.md").read_text()
    assert "### Design notes" in card and notes in card
    (tmp_path / "mine.toml").write_text((out / "spec.toml").read_text())
    mine, _ = build_model_dir(load_hand_spec(tmp_path / "mine.toml"), tmp_path / "mine")
    assert "### Design notes" not in (mine / "README.md").read_text()


def test_build_json(tmp_path, capsys):
    out = tmp_path / "hand"
    assert main(["build", "--out", str(out), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) == {
        "dofs",
        "joints",
        "actuators",
        "mass_kg",
        "length_mm",
        "breadth_mm",
        "out",
    }
    assert result["dofs"] == 7 and result["out"] == str(out)
    assert sorted(p.name for p in out.iterdir()) == sorted([*TEXT_FILES, "hand.png"])
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "staging left behind"


def test_render_cli(tmp_path, capsys):
    out = tmp_path / "fist.png"
    qpos = ["60"] * 12 + ["90", "62", "0", "0"]
    assert (
        main(
            [
                "render",
                "--camera",
                "side",
                "--qpos",
                *qpos,
                "--out",
                str(out),
                "--width",
                "200",
                "--height",
                "150",
            ]
        )
        == 0
    )
    assert iio.imread(out).shape == (150, 200, 3)
    model_out = tmp_path / "model.png"
    assert (
        main(
            [
                "render",
                "--model",
                str(COMMITTED / "scene.xml"),
                "--key",
                "home",
                "--out",
                str(model_out),
            ]
        )
        == 0
    )
    assert iio.imread(model_out).shape == (480, 640, 3)


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["render", "--qpos", "1", "2", "--out", "x.png"], "--qpos: 2 values given; accepted: 16"),
        (["render", "--key", "nope", "--out", "x.png"], "--key 'nope' does not exist"),
        (["render", "--camera", "nope", "--out", "x.png"], "camera 'nope' does not exist"),
        (["render", "--out", "x.jpg"], "accepted: a file name ending in .png"),
        (["render", "--model", "missing.xml", "--out", "x.png"], "missing.xml: no such file"),
        (["render", "--qpos", "a", "--out", "x.png"], "--qpos: a: not a number"),
        (["build", "--colour"], "unrecognized arguments: --colour"),
    ],
)
def test_cli_bad_input(tmp_path, monkeypatch, capsys, argv, expected):
    monkeypatch.chdir(tmp_path)
    status, err = run_cli(argv, capsys)
    assert status == 2
    assert expected in err and err.count("\n") == 1, err
    assert list(tmp_path.iterdir()) == []


def test_model_without_required_structure_is_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "bad.xml"
    bad.write_text(
        "<mujoco><worldbody><geom size='1' type='sphere' bogus='1'/></worldbody></mujoco>"
    )
    assert main(["render", "--model", str(bad), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "does not compile" in err and err.count("\n") == 1
