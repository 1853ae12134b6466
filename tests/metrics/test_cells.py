"""Swept volumes on the grid: a still ball fills its volume, a moving one its capsule."""

import numpy as np

from mjhand.metrics.cells import swept_cells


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
