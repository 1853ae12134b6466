"""Finger bases: the arch (x, y), the spread angle fitted to the paper, the z rule."""

import math

import numpy as np
import pytest

from mjhand.paper import PAPER_BASES
from mjhand.placement.layout import DEFAULT_SPREAD_DEG, base_layout
from mjhand.placement.measures import hand_breadth_mm, hand_length_mm

CHILD_LENGTH = 127.5
CHILD_BREADTH = 63.2


def test_child_z_rule_against_the_paper(child):
    z = {f.name: f.base_mm[2] for f in child.fingers}
    assert z["middle"] == 0.0
    assert abs(z["index"] - PAPER_BASES["index"][0][2]) <= 0.2  # rule -1.9, table -1.8
    assert abs(z["ring"] - PAPER_BASES["ring"][0][2]) <= 0.2  # rule -2.7, table -2.7
    # The rule gives -5.8 for the little finger; the paper's table says -6.8.
    assert z["little"] == pytest.approx(21.4 - 15.7 - (29.7 - 18.2))
    assert z["little"] - PAPER_BASES["little"][0][2] == pytest.approx(1.0)
    assert child.tip_plane_mm == pytest.approx(18.2 - 29.7)


def test_child_bases_beside_the_paper(child):
    middle = child.finger("middle").base_mm
    assert middle == (60.5, 0.0, 0.0)
    errors = {}
    for finger in child.fingers:
        x, y, _ = PAPER_BASES[finger.name][0]
        errors[finger.name] = math.hypot(finger.base_mm[0] - x, finger.base_mm[1] - y)
    # One spread angle for the whole arch: within 3 mm of each of the paper's bases.
    assert max(errors.values()) < 3.0
    assert hand_breadth_mm(child.spec) == pytest.approx(CHILD_BREADTH, abs=2e-3)
    assert hand_length_mm(child.spec) == pytest.approx(CHILD_LENGTH)


def test_default_spread_is_the_best_fit_to_the_paper(spec):
    widths = {f.name: f.width_mm.proximal for f in spec.fingers}

    def rms(spread):
        xy, _ = base_layout(60.5, widths, hand_breadth_mm(spec), spread)
        d2 = [
            (xy[n][0] - PAPER_BASES[n][0][0]) ** 2 + (xy[n][1] - PAPER_BASES[n][0][1]) ** 2
            for n in ("index", "ring", "little")
        ]
        return math.sqrt(sum(d2) / 3)

    grid = np.round(np.arange(0.0, 45.0, 0.1), 1)
    best = grid[int(np.argmin([rms(s) for s in grid]))]
    assert best == DEFAULT_SPREAD_DEG
    assert rms(DEFAULT_SPREAD_DEG) == pytest.approx(1.62, abs=0.01)
