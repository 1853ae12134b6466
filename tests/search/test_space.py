"""The search space: the shipped default, and bad space files refused with one line."""

import pytest

from mjhand.search import default_space
from tests.conftest import SMALL_SPACE, run_cli


def test_the_default_space_has_the_issues_40131_bases(spec):
    space = default_space(spec)
    assert space.size == len(space.candidates()) == 40131
    assert space.rsd_threshold_percent == 20.0


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (SMALL_SPACE.replace("step = 14.0", "step = 0.0"), "x_mm.step = 0.0: out of range"),
        (SMALL_SPACE.replace("step = 14.0", "step = -1.0"), "x_mm.step = -1.0: out of range"),
        (SMALL_SPACE.replace("min = -40.0", "min = 40.0"), "x_mm = "),
        (SMALL_SPACE + "w_mm = 3\n", "w_mm: unknown key"),
        (SMALL_SPACE.replace("min = -2.0", "min = 'a'"), "y_mm.min = 'a': expected a number"),
        ("x_mm = 1", "missing"),
    ],
)
def test_bad_spaces_exit_2_with_one_line(tmp_path, capsys, text, message):
    space = tmp_path / "bad.toml"
    space.write_text(text)
    status, err = run_cli(["search", "--space", str(space), "--out", str(tmp_path)], capsys)
    assert status == 2
    assert err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "candidates.csv").exists()


def test_the_default_space_is_measured_on_the_hand(adult):
    """The default space is the thenar region measured on the hand: x over a third of the
    way to the middle MCP, y about the index side, z from the fingertip plane up to the
    finger base plane; another length steps in whole half-cells of the TOI's grid (so bases
    share their swept thumb volumes). Mutation checked: scaling the child's box instead gives
    a floor of -17.9 mm on a 190 mm hand, above its fingertip plane, and fails."""
    from mjhand.metrics.opposability import DEFAULT_CELL_MM
    from mjhand.model.geometry import hand_geometry
    from mjhand.units import mm_from_m

    spec = adult.spec
    space = default_space(spec)
    for axis in (space.x_mm, space.y_mm, space.z_mm):
        grains = axis.step / (DEFAULT_CELL_MM / 2.0)
        assert grains == pytest.approx(round(grains)) and grains >= 1.0
    step = space.z_mm.step
    plane = mm_from_m(hand_geometry(spec).fingertip_plane)
    assert plane - step < space.z_mm.min <= plane and space.z_mm.max == 0.0
    middle, index = (
        next(f.base_mm for f in spec.fingers if f.name == n) for n in ("middle", "index")
    )
    assert space.x_mm.max == pytest.approx(middle[0] / 3.0, abs=step / 2 + 0.01)
    assert space.y_mm.max == pytest.approx(0.75 * index[1], abs=step / 2 + 0.01)
    assert space.y_mm.min == pytest.approx(-index[1] / 3.0, abs=step / 2 + 0.01)
    assert space.theta_deg.step == 5.0
