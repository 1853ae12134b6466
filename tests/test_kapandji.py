"""The 16-target Kapandji test on the default child hand and on bad thumb bases."""

import json

import mujoco
import numpy as np
import pytest

from mjhand.cli import main
from mjhand.ik import ContactIK
from mjhand.kapandji import POSITIONS, run_kapandji, thumb_base_of
from mjhand.model import build_model

from conftest import run_cli

FINGERS = ("index", "middle", "ring", "little")


@pytest.fixture(scope="module")
def default_result(scene_model):
    return run_kapandji(scene_model, thumb_base=thumb_base_of(scene_model))


def test_thumb_base_is_read_from_the_model(scene_model):
    base = thumb_base_of(scene_model)
    assert (base.x_mm, base.y_mm, base.z_mm, base.theta_deg) == pytest.approx((12, 2, -5, 45))


def test_every_verdict_follows_the_verified_figures(default_result):
    """Reached means error <= tol and min distance >= -eps, as a fresh mj_forward measured."""
    rows = {(t.finger, t.position): t for t in default_result.targets}
    assert list(rows) == [(f, p) for f in FINGERS for p in POSITIONS]
    for t in default_result.targets:
        assert t.reached == (t.error_mm <= 1.0 and t.min_distance_mm >= -0.5), t.site
        # The solver never accepts a pose deeper than eps, reached or not.
        assert t.min_distance_mm >= -0.5 - 1e-6, t.site
    assert default_result.reached == sum(t.reached for t in default_result.targets)
    assert default_result.passed == (default_result.reached == 16)


def test_the_paper_base_cannot_bring_the_pulp_to_the_index_mcp(spec, default_result):
    """Why the paper's child hand fails the 16 targets with the paper's base: over every
    joint value of the thumb and the index (collisions ignored), the pulp stays more than
    the 1 mm tolerance from the index MCP target. The bound is the search screen's (see
    mjhand/search.py); the IK's error there is at least that. This test fails, and the
    design question reopens, when a spec makes that target reachable."""
    from mjhand.geometry import hand_geometry
    from mjhand.search import TARGETS, ReachScreen

    bound = ReachScreen.of(hand_geometry(spec)).bounds(np.array([[12.0, 2.0, -5.0, 45.0]]))[0]
    index_mcp = TARGETS.index("index_mcp")
    assert bound[index_mcp] > 1.0
    solved = {f"{t.finger}_{t.position}": t.error_mm for t in default_result.targets}
    for name, lower in zip(TARGETS, bound, strict=True):
        assert solved[name] >= lower - 1e-6, name


def test_replaying_the_joint_values_reproduces_each_target(scene_model, default_result):
    """The JSON's joint values, put in a fresh MjData, give the same error and distance."""
    ik = ContactIK(scene_model)
    data = json.loads(json.dumps(default_result.as_dict()))
    for row, target in zip(data["targets"], default_result.targets, strict=True):
        q = scene_model.key("home").qpos.copy()
        joints = ["thumb_cmc_abd", "thumb_cmc_flex", "thumb_mcp"]
        for joint, value in zip(joints, row["q_thumb_deg"], strict=True):
            q[scene_model.joint(joint).qposadr[0]] = np.radians(value)
        q[scene_model.joint(f"{row['finger']}_mcp").qposadr[0]] = np.radians(row["q_finger_deg"])
        q = ik.couple(q)
        check = ik.check(q, "thumb_pulp", f"{row['finger']}_{row['position']}_target")
        assert check.error * 1e3 == pytest.approx(target.error_mm, abs=0.01)
        assert check.min_distance * 1e3 == pytest.approx(target.min_distance_mm, abs=0.01)


def test_clinical_score_is_reported(default_result):
    assert [p for p, _ in default_result.clinical] == list(range(1, 11))
    assert 0 <= default_result.kapandji_score <= 10
    assert default_result.as_dict()["kapandji_score"] == default_result.kapandji_score


def test_same_seed_same_json(scene_model):
    a = run_kapandji(scene_model, seed=3, targets=["ring_tip", "little_mcp"])
    b = run_kapandji(scene_model, seed=3, targets=["ring_tip", "little_mcp"])
    assert json.dumps(a.as_dict()) == json.dumps(b.as_dict())


@pytest.mark.parametrize(
    "base",
    [(12.0, 2.0, -5.0, -45.0), (12.0, -38.0, -5.0, 45.0)],
    ids=["theta_minus_45", "40mm_toward_little"],
)
def test_a_bad_base_fails_and_names_the_unreached_targets(capsys, base):
    argv = [
        "kapandji",
        "--thumb-base",
        *map(str, base),
        "--target",
        "index_tip",
        "--target",
        "little_tip",
        "--json",
    ]
    assert main(argv) == 1
    result = json.loads(capsys.readouterr().out)
    assert not result["passed"]
    unreached = [t for t in result["targets"] if not t["reached"]]
    assert unreached and all(t["error_mm"] > 1.0 or t["min_distance_mm"] < -0.5 for t in unreached)


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["kapandji", "--thumb-base", "12", "2", "-5"], "expected 4 arguments"),
        (["kapandji", "--thumb-base", "12", "2", "x", "45"], "invalid float value: 'x'"),
        (["kapandji", "--target", "index_nail"], "target 'index_nail' does not exist"),
        (["kapandji", "--tol", "0"], "--tol 0.0: accepted: > 0"),
        (["kapandji", "--thumb-base", "12", "2", "-5", "nan"], "theta_z = nan"),
    ],
)
def test_bad_input(capsys, argv, expected):
    status, err = run_cli(argv, capsys)
    assert status == 2
    assert expected in err and err.count("\n") == 1, err


def test_model_without_required_sites(tmp_path, capsys):
    path = tmp_path / "hand.xml"
    path.write_text(build_model_without_pulp())
    assert main(["kapandji", "--model", str(path)]) == 2
    assert "no site named 'thumb_pulp'" in capsys.readouterr().err


def build_model_without_pulp() -> str:
    from mjhand.spec import default_spec

    xml = build_model(default_spec()).hand_xml
    return "\n".join(line for line in xml.splitlines() if 'name="thumb_pulp"' not in line)


def test_kapandji_on_a_model_file(tmp_path, capsys, hand):
    path = tmp_path / "hand.xml"
    path.write_text(hand.hand_xml)
    main(["kapandji", "--model", str(path), "--target", "index_tip", "--json"])
    result = json.loads(capsys.readouterr().out)
    assert result["thumb_base"] == {"x_mm": 12.0, "y_mm": 2.0, "z_mm": -5.0, "theta_deg": 45.0}
    model = mujoco.MjModel.from_xml_path(str(path))
    assert model.nu == 7


def test_committed_kapandji_render_matches_a_fresh_one(scene_model, tmp_path):
    import imageio.v3 as iio

    from mjhand.kapandji import render_kapandji

    from conftest import REPO

    result = run_kapandji(scene_model, targets=["index_tip"])
    (path, _) = render_kapandji(scene_model, result, tmp_path)
    committed = iio.imread(REPO / "renders" / "kapandji" / "index_tip.png").astype(int)
    assert np.abs(committed - iio.imread(path).astype(int)).mean() < 1.0, (
        "renders/kapandji drifted: run `mjhand kapandji --render renders/kapandji`"
    )
