"""The 16-target Kapandji test on the default child hand and on bad thumb bases."""

import json

import mujoco
import numpy as np
import pytest

from mjhand.cli import main
from mjhand.metrics.ik import ContactIK
from mjhand.metrics.kapandji import run_kapandji, thumb_base_of
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.model.mjcf import build_model
from mjhand.names import FINGERS, POSITIONS
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def default_result(default_kapandji):
    return default_kapandji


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


def test_the_paper_base_passes(default_result):
    """The default hand with the paper's base (12, 2, -5) mm, 45 deg reaches all 16 targets,
    by the full MuJoCo check and by the paper's own sphere criterion, each well inside the
    tolerance: the IK converges toward 0.25 mm instead of stopping at the first iterate
    under 1 mm."""
    assert default_result.passed, default_result.table()
    assert default_result.paper_reached == 16
    for t in default_result.targets:
        assert t.error_mm <= 0.5, t.site
        assert t.paper.sphere_distance_mm >= t.paper.required_mm, t.site


def test_the_screen_bounds_every_solved_error(reach_screen, default_result):
    """The search screen's lower bound on each target's error holds for the IK's answers."""
    from mjhand.names import TARGETS

    bound = reach_screen.bounds(np.array([[12.0, 2.0, -5.0, 45.0]]))[0]
    solved = {f"{t.finger}_{t.position}": t.error_mm for t in default_result.targets}
    assert bound.max() <= 1.0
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
    # Positions 3-9 are targets of the 16-target test, and the same results.
    rows = {t.site: t for t in default_result.targets}
    for _, result in default_result.clinical[2:9]:
        assert result is rows[result.site]
    assert 0 <= default_result.kapandji_score <= 10
    assert default_result.as_dict()["kapandji_score"] == default_result.kapandji_score


def test_same_seed_same_json(scene_model):
    seed3 = KapandjiSettings(seed=3)
    a = run_kapandji(scene_model, settings=seed3, targets=["ring_tip", "little_mcp"])
    b = run_kapandji(scene_model, settings=seed3, targets=["ring_tip", "little_mcp"])
    assert json.dumps(a.as_dict()) == json.dumps(b.as_dict())


def test_target_order_does_not_change_results(scene_model, default_result):
    """Each target draws from its own random stream: running them in another order, or
    alone, gives the same figures (mutation checked: one shared generator fails this)."""
    names = ["little_dip", "index_pip", "middle_tip"]
    reordered = run_kapandji(scene_model, targets=names, order=names[::-1])
    full = {t.site: t.as_dict() for t in default_result.targets}
    for t in reordered.targets:
        assert t.as_dict() == full[t.site]


def test_the_json_is_identical_across_processes(tmp_path):
    """Two separate processes write byte-identical JSON (no state shared between them)."""
    import subprocess
    import sys

    argv = [sys.executable, "-m", "mjhand", "kapandji", "--target", "ring_pip", "--json"]
    outs = [subprocess.run(argv, capture_output=True, check=True).stdout for _ in range(2)]
    assert outs[0] == outs[1] and json.loads(outs[0])["targets"][0]["reached"]


BAD_BASE_TARGETS = ["index_tip", "middle_pip", "little_tip"]


@pytest.mark.parametrize(
    "base",
    [(12.0, 2.0, -5.0, -45.0), (12.0, -38.0, -5.0, 45.0)],
    ids=["theta_minus_45", "40mm_toward_little"],
)
def test_a_bad_base_fails_and_names_the_unreached_targets(capsys, default_result, base):
    """Targets the paper's base reaches are lost at a bad base, and the table names them."""
    argv = ["kapandji", "--thumb-base", *map(str, base)]
    for target in BAD_BASE_TARGETS:
        argv += ["--target", target]
    assert main([*argv, "--json"]) == 1
    result = json.loads(capsys.readouterr().out)
    assert not result["passed"]
    good = {f"{t.finger}_{t.position}": t.reached for t in default_result.targets}
    assert all(good[name] for name in BAD_BASE_TARGETS)
    lost = [f"{t['finger']}_{t['position']}" for t in result["targets"] if not t["reached"]]
    assert lost
    for t in result["targets"]:
        if not t["reached"]:
            assert t["error_mm"] > 1.0 or t["min_distance_mm"] < -0.5
    assert main(argv) == 1
    table = capsys.readouterr().out
    line = next(x for x in table.splitlines() if x.startswith("not reached: "))
    assert all(f"{name}_target" in line for name in lost)


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["kapandji", "--thumb-base", "12", "2", "-5"], "expected 4 arguments"),
        (["kapandji", "--thumb-base", "12", "2", "x", "45"], "--thumb-base: x: not a number"),
        (["kapandji", "--target", "index_nail"], "--target: index_nail: no such Kapandji target"),
        (["kapandji", "--tol", "0"], "--tol: 0: out of range; accepted: a number > 0"),
        (["kapandji", "--thumb-base", "12", "2", "-5", "nan"], "--thumb-base: nan: out of range"),
        (["kapandji", "--thumb-base", "12", "2", "-5", "200"], "--thumb-base 12 2 -5 200: thumb"),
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
    """Within a drift that the same contact with the thumb turned 1 deg exceeds.

    Mutation checked: the control (thumb_cmc_abd + 1 deg; measured drift 0.17 mean, 0.06 %
    of pixels) is caught; under the old limit (mean < 1) it passed.
    """
    import dataclasses

    import imageio.v3 as iio

    from mjhand.metrics.kapandji import render_kapandji
    from tests.conftest import REPO, assert_no_drift

    result = run_kapandji(scene_model, targets=["index_tip"])
    (path, _) = render_kapandji(scene_model, result, tmp_path / "fresh")
    committed = iio.imread(REPO / "renders" / "kapandji" / "index_tip.png")
    drifted = "renders/kapandji drifted: run `mjhand kapandji --render renders/kapandji`"
    assert_no_drift(committed, iio.imread(path), drifted)
    target = result.targets[0]
    q = target.q.copy()
    q[scene_model.joint("thumb_cmc_abd").qposadr[0]] += np.radians(1.0)
    moved = dataclasses.replace(result, targets=(dataclasses.replace(target, q=q),))
    (path, _) = render_kapandji(scene_model, moved, tmp_path / "moved")
    with pytest.raises(AssertionError):
        assert_no_drift(committed, iio.imread(path), "1 deg")
