"""Thumb Opposability Index: the grid volumes, the formula, the sampling's convergence."""

import json

import numpy as np
import pytest

from mjhand.cli import main
from mjhand.geometry import hand_geometry
from mjhand.opposability import swept_cells, thumb_opposability

from conftest import run_cli


@pytest.fixture(scope="module")
def default(spec):
    return thumb_opposability(hand_geometry(spec))


def test_a_still_ball_fills_its_volume():
    radius, cell = 8e-3, 2e-3
    cells = swept_cells(np.zeros((1, 3)), radius, cell)
    ball = 4 / 3 * np.pi * (radius / cell) ** 3
    assert abs(len(cells) - ball) / ball < 0.15


def test_a_swept_ball_covers_a_capsule():
    radius, cell, length = 5e-3, 1e-3, 40e-3
    centres = np.linspace([0, 0, 0], [length, 0, 0], 200)
    capsule = np.pi * (radius / cell) ** 2 * (length / cell) + 4 / 3 * np.pi * (radius / cell) ** 3
    assert abs(len(swept_cells(centres, radius, cell)) - capsule) / capsule < 0.1


def test_formula(default):
    total = sum(v for f in default.volumes_mm3.values() for v in f.values())
    assert default.toi == pytest.approx(total / default.thumb_length_mm**3)
    assert default.thumb_length_mm == pytest.approx(30.8 + 22.6 + 20.7)
    per_finger = np.array(list(default.per_finger_mm3.values()))
    assert default.rsd_percent == pytest.approx(per_finger.std() / per_finger.mean() * 100)
    # Every finger's tip shares volume with the thumb tip: the thumb opposes all four.
    assert all(default.volumes_mm3[f]["tip"] > 0 for f in default.volumes_mm3)


def test_weights(spec, default):
    geometry = hand_geometry(spec)
    zero = {f: {p: 0.0 for p in ("mcp", "pip", "dip", "tip")} for f in default.volumes_mm3}
    assert thumb_opposability(geometry, weights=zero).toi == 0.0
    double = {f: {p: 2.0 for p in ("mcp", "pip", "dip", "tip")} for f in default.volumes_mm3}
    assert thumb_opposability(geometry, weights=double).toi == pytest.approx(2 * default.toi)


def test_doubling_the_sampling_changes_toi_by_less_than_2_percent(spec, default):
    finer = thumb_opposability(
        hand_geometry(spec),
        thumb_samples=2 * default.thumb_samples,
        finger_samples=2 * default.finger_samples - 1,
    )
    assert abs(finer.toi - default.toi) / default.toi < 0.02, (default.toi, finer.toi)


def test_a_thumb_far_from_the_fingers_opposes_nothing(spec):
    far = thumb_opposability(hand_geometry(spec.with_thumb_base(-200, 0, 0, 45)))
    assert far.toi == 0.0


def test_cli_json_is_deterministic(capsys):
    outputs = []
    for _ in range(2):
        assert main(["toi", "--json"]) == 0
        outputs.append(capsys.readouterr().out)
    assert outputs[0] == outputs[1]
    result = json.loads(outputs[0])
    assert set(result) >= {
        "toi",
        "rsd_percent",
        "thumb_length_mm",
        "cell_mm",
        "volumes_mm3",
        "per_finger_mm3",
    }


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["toi", "--cell", "0"], "--cell 0.0: accepted: 0.25 .. 10 mm"),
        (["toi", "--thumb-base", "1", "2"], "expected 4 arguments"),
    ],
)
def test_bad_input(capsys, argv, expected):
    status, err = run_cli(argv, capsys)
    assert status == 2 and expected in err and err.count("\n") == 1
