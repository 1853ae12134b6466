"""Where the thumb-axis search (:mod:`mjhand.search.axes`) draws: a candidate set of thumb
axes, CMC order and pulp (:class:`AxisCandidate`), the angles it is written in, and the space
candidates are drawn from (:class:`AxisSpace`)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from mjhand.errors import MjhandError
from mjhand.names import CMC_ORDERS
from mjhand.spec import HandSpec
from mjhand.spec.types import ThumbAxes
from mjhand.units import deg_from_rad, rad_from_deg

AXES = ("cmc_abd", "cmc_flex", "mcp")
"""The searched axes; the IP shares the MCP's."""

MIN_OFF_X = 0.1
"""A flexion axis needs sin(angle to x) >= this (the spec reader's rule, about 6 deg)."""


def axis_of(azimuth_deg: float, elevation_deg: float) -> tuple[float, float, float]:
    """The unit axis at ``azimuth_deg`` about z from x and ``elevation_deg`` from x-y."""
    az, el = rad_from_deg(azimuth_deg), rad_from_deg(elevation_deg)
    return (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))


def angles_of(axis: tuple[float, float, float]) -> tuple[float, float]:
    """(azimuth, elevation) [deg] of a non-zero axis: the inverse of :func:`axis_of`."""
    x, y, z = (float(v) for v in axis)
    norm = math.sqrt(x * x + y * y + z * z)
    azimuth, elevation = math.atan2(y, x), math.asin(max(-1.0, min(1.0, z / norm)))
    return float(deg_from_rad(azimuth)), float(deg_from_rad(elevation))


class AxisCandidate(NamedTuple):
    """One set of thumb axes and a pulp: (azimuth, elevation) [deg] per axis of :data:`AXES`."""

    cmc_abd: tuple[float, float]
    cmc_flex: tuple[float, float]
    mcp: tuple[float, float]
    pulp_deg: float
    cmc_order: str = CMC_ORDERS[0]

    def axes(self) -> ThumbAxes:
        """The spec's axes (the IP's is the MCP's), unit vectors in the thumb base frame."""
        mcp = axis_of(*self.mcp)
        return ThumbAxes(axis_of(*self.cmc_abd), axis_of(*self.cmc_flex), mcp, mcp)

    def apply(self, spec: HandSpec) -> HandSpec:
        """``spec`` with these axes and this pulp."""
        thumb = dataclasses.replace(
            spec.thumb, axis=self.axes(), pulp_deg=self.pulp_deg, cmc_order=self.cmc_order
        )
        return dataclasses.replace(spec, thumb=thumb)

    def as_dict(self) -> dict:
        """Angles and the unit axes, rounded for a reader."""
        out: dict[str, Any] = {}
        for name, axis in zip(AXES, self.axes(), strict=False):
            az, el = getattr(self, name)
            out[name] = {
                "azimuth_deg": round(az, 4),
                "elevation_deg": round(el, 4),
                "axis": [round(v, 4) for v in axis],
            }
        out["pulp_deg"] = round(self.pulp_deg, 4)
        out["cmc_order"] = self.cmc_order
        return out


def spec_candidate(spec: HandSpec) -> AxisCandidate:
    """The spec's own axes and pulp as a candidate (its IP axis is taken to be its MCP's)."""
    axis = spec.thumb.axis
    return AxisCandidate(
        angles_of(axis.cmc_abd),
        angles_of(axis.cmc_flex),
        angles_of(axis.mcp),
        spec.thumb.pulp_deg,
        spec.thumb.cmc_order,
    )


@dataclass(frozen=True)
class AxisSpace:
    """Where candidates are drawn: each angle uniform within ``spread_deg`` of the spec's
    (elevations clipped to -90..90), the pulp uniform in ``pulp_deg`` [deg], the CMC order
    one of ``orders`` (each as likely)."""

    spread_deg: float = 30.0
    pulp_deg: tuple[float, float] = (30.0, 90.0)
    orders: tuple[str, ...] = CMC_ORDERS

    def __post_init__(self):
        if not (isinstance(self.spread_deg, int | float) and 0.0 < self.spread_deg <= 180.0):
            raise MjhandError(f"spread {self.spread_deg!r} deg: accepted: more than 0, up to 180")
        lo, hi = self.pulp_deg
        if not (0.0 <= lo <= hi <= 90.0):
            raise MjhandError(
                f"pulp range {lo:g} {hi:g} deg: accepted: LO <= HI, both within 0..90 deg"
            )
        if not self.orders or any(o not in CMC_ORDERS for o in self.orders):
            raise MjhandError(
                f"orders {self.orders!r}: accepted: one or more of {', '.join(CMC_ORDERS)}"
            )

    def as_dict(self) -> dict:
        return {
            "spread_deg": self.spread_deg,
            "pulp_deg": list(self.pulp_deg),
            "orders": list(self.orders),
        }

    def candidates(self, spec: HandSpec, n: int, seed: int) -> list[AxisCandidate]:
        """``n`` candidates: the spec's own first, then seeded draws (``default_rng([seed,
        k])`` for candidate k). A flexion axis drawn within about 6 deg of the thumb's long
        axis (which the spec reader refuses) is drawn again from the same stream."""
        if not (isinstance(n, int) and n >= 1):
            raise MjhandError(f"candidates {n!r}: accepted: a whole number, 1 or more")
        own = spec_candidate(spec)
        out = [own]
        for k in range(1, n):
            rng = np.random.default_rng([seed, k])
            order = self.orders[int(rng.integers(len(self.orders)))]
            out.append(self.around(own, rng, self.spread_deg, order, self.pulp_deg))
        return out

    def around(
        self,
        centre: AxisCandidate,
        rng: np.random.Generator,
        spread_deg: float,
        order: str,
        pulp_deg: tuple[float, float] | None = None,
    ) -> AxisCandidate:
        """One candidate with each angle within ``spread_deg`` of ``centre``'s, in CMC
        ``order``; its pulp in ``pulp_deg``, by default within ``spread_deg`` of the
        centre's (inside the space's range). A flexion axis drawn within about 6 deg of the
        thumb's long axis (which the spec reader refuses) is drawn again from the same
        stream."""
        angles: list[tuple[float, float]] = []
        for name in AXES:
            az0, el0 = getattr(centre, name)
            while True:
                az = az0 + rng.uniform(-spread_deg, spread_deg)
                el = float(np.clip(el0 + rng.uniform(-spread_deg, spread_deg), -90, 90))
                az = (az + 180.0) % 360.0 - 180.0
                if name == "cmc_abd" or math.hypot(*axis_of(az, el)[1:]) >= MIN_OFF_X:
                    break
            angles.append((round(float(az), 6), round(el, 6)))
        if pulp_deg is None:
            lo, hi = self.pulp_deg
            near = (centre.pulp_deg - spread_deg, centre.pulp_deg + spread_deg)
            pulp_deg = (max(lo, near[0]), min(hi, near[1]))
        pulp = rng.uniform(*pulp_deg)
        cmc_abd, cmc_flex, mcp = angles  # one pair per axis of AXES
        return AxisCandidate(cmc_abd, cmc_flex, mcp, round(float(pulp), 6), order)
