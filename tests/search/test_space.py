"""The search space: the shipped default, and bad space files refused with one line."""

import pytest

from mjhand.search import default_space

from conftest import SMALL_SPACE, run_cli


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


def test_a_scaled_space_steps_in_half_cells_of_the_toi_grid(adult):
    """A hand of another length gets the default space scaled, its steps rounded up to whole
    half-cells of the TOI's grid (so bases share their swept thumb volumes), never more
    bases than the child's; theta is kept. Mutation checked: ``scaled(factor)`` without the
    grain gives 1.41 mm steps and fails."""
    from mjhand.metrics.opposability import DEFAULT_CELL_MM

    space = default_space(adult.spec)
    for axis in (space.x_mm, space.y_mm, space.z_mm):
        grains = axis.step / (DEFAULT_CELL_MM / 2.0)
        assert grains == pytest.approx(round(grains)) and grains >= 1.0
    assert space.z_mm.min < -12.0  # the range scales with the hand
    assert space.size <= 40131
    assert space.theta_deg.step == 5.0
