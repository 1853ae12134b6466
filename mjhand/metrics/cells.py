"""Swept volumes on a Cartesian grid, as the Thumb Opposability Index
(:mod:`mjhand.metrics.opposability`) measures them: the cells within a ball's radius of the
cells its centre visits (the grid dilation by the ball), and the cells two such sets share.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage


def swept_cells(centres: np.ndarray, radius: float, cell: float) -> np.ndarray:
    """Cells (integer coordinates, K x 3) within ``radius`` of any of ``centres`` [m].

    The centres' cells are marked on a dense grid; a cell counts when its centre lies within
    the radius of a marked cell's centre (the grid dilation by a ball of ``radius``).
    """
    return dilated_cells(np.floor(centres / cell).astype(np.int64), radius / cell)


def dilated_cells(index: np.ndarray, radius_cells: float) -> np.ndarray:
    """Cells (K x 3) within ``radius_cells`` of any of the marked cells ``index`` (M x 3)."""
    pad = int(np.ceil(radius_cells)) + 1
    origin = index.min(axis=0) - pad
    shape = index.max(axis=0) - origin + pad + 1
    return np.argwhere(dilate(index - origin, shape, radius_cells)) + origin


def dilate(marked: np.ndarray, shape, radius_cells: float) -> np.ndarray:
    """Which cells of a grid of ``shape`` lie within ``radius_cells`` of a ``marked`` cell.

    The exact Euclidean distance transform gives each cell's distance to the nearest marked
    cell; its square is an integer, recovered exactly by rounding.
    """
    grid = np.ones(shape, dtype=bool)
    grid[marked[:, 0], marked[:, 1], marked[:, 2]] = False
    squared = np.rint(ndimage.distance_transform_edt(grid) ** 2)
    return squared <= radius_cells * radius_cells


def shared_cells(a: np.ndarray, b: np.ndarray) -> int:
    """How many cells (rows) two cell sets have in common."""
    lo = np.minimum(a.min(axis=0), b.min(axis=0))
    span = np.maximum(a.max(axis=0), b.max(axis=0)) - lo + 1
    strides = np.array([span[1] * span[2], span[2], 1])
    return len(np.intersect1d((a - lo) @ strides, (b - lo) @ strides, assume_unique=True))
