"""The one place where the spec's units (mm, deg, g) become the model's (m, rad, kg).

The spec speaks millimetres and degrees because the paper does; the MJCF and every
computation on it are in metres and radians.
"""

from __future__ import annotations

import math

import numpy as np

MM = 1e-3
"""Metres per millimetre."""

DEG = math.pi / 180.0
"""Radians per degree."""

GRAM = 1e-3
"""Kilograms per gram."""


def _scale(value, factor: float):
    array = np.asarray(value, dtype=float) * factor
    return float(array) if array.ndim == 0 else array


def m_from_mm(value_mm):
    """Millimetres to metres (a scalar stays a float, a sequence becomes an array)."""
    return _scale(value_mm, MM)


def mm_from_m(value_m):
    """Metres to millimetres."""
    return _scale(value_m, 1.0 / MM)


def rad_from_deg(value_deg):
    """Degrees to radians."""
    return _scale(value_deg, DEG)


def deg_from_rad(value_rad):
    """Radians to degrees."""
    return _scale(value_rad, 1.0 / DEG)


def kg_from_g(value_g):
    """Grams to kilograms."""
    return _scale(value_g, GRAM)


def g_from_kg(value_kg):
    """Kilograms to grams."""
    return _scale(value_kg, 1.0 / GRAM)
