"""The search space: the candidate thumb bases, read from TOML.

A space gives each of x, y, z [mm] and theta [deg] an interval (min, max, step) and the
sigma_r threshold a kept base must stay under; its candidates are the grid of every
combination. :func:`default_space` is mjhand's shipped space, scaled to the hand.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from mjhand import data as shipped
from mjhand.config import Reader, read_text
from mjhand.errors import MjhandError
from mjhand.metrics.opposability import DEFAULT_CELL_MM
from mjhand.paper import CHILD_LENGTH_MM
from mjhand.placement import hand_length_mm
from mjhand.spec import HandSpec

DEFAULT_SPACE = shipped.path("spaces", "default")
AXES = ("x_mm", "y_mm", "z_mm", "theta_deg")
MAX_CANDIDATES = 2_000_000


class SpaceError(MjhandError):
    """A search space file is malformed."""


@dataclass(frozen=True)
class Interval:
    min: float
    max: float
    step: float

    def values(self) -> np.ndarray:
        count = math.floor((self.max - self.min) / self.step + 1e-9) + 1
        return np.round(self.min + self.step * np.arange(count), 9)


@dataclass(frozen=True)
class SearchSpace:
    x_mm: Interval
    y_mm: Interval
    z_mm: Interval
    theta_deg: Interval
    rsd_threshold_percent: float = 20.0

    def candidates(self) -> np.ndarray:
        """Every base (N, 4): x, y, z [mm], theta [deg]; x varies slowest."""
        axes = [getattr(self, a).values() for a in AXES]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)

    @property
    def size(self) -> int:
        return math.prod(len(getattr(self, a).values()) for a in AXES)

    def scaled(self, factor: float, grain: float | None = None) -> SearchSpace:
        """The lengths (bounds and steps) times ``factor``; theta kept. ``grain`` [mm]: each
        scaled step rounded up to a whole number of grains (so the space has at most as many
        bases as before)."""

        def step(value: float) -> float:
            return value if grain is None else max(1, math.ceil(value / grain - 1e-9)) * grain

        def scale(i: Interval) -> Interval:
            return Interval(i.min * factor, i.max * factor, step(i.step * factor))

        return replace(self, x_mm=scale(self.x_mm), y_mm=scale(self.y_mm), z_mm=scale(self.z_mm))

    def as_dict(self) -> dict:
        out: dict[str, Any] = {a: asdict(getattr(self, a)) for a in AXES}
        out["rsd_threshold_percent"] = self.rsd_threshold_percent
        return out


class _SpaceReader(Reader):
    what = "space"
    error = SpaceError

    def interval(self, value: Any, path: str, bound: float, unit: str) -> Interval:
        table = self.table(value, path, ("min", "max", "step"))
        lo = self.number(table["min"], f"{path}.min", -bound, bound, unit=unit)
        hi = self.number(table["max"], f"{path}.max", -bound, bound, unit=unit)
        step = self.number(table["step"], f"{path}.step", 0.0, bound, lo_open=True, unit=unit)
        if lo > hi:
            raise self.fail(path, f" = {value!r}: min > max, no point; accepted: min <= max")
        return Interval(lo, hi, step)

    def space(self, data: dict) -> SearchSpace:
        self.table(data, "", AXES, ("rsd_threshold_percent",))
        lengths = {a: self.interval(data[a], a, 500.0, "mm") for a in AXES[:3]}
        theta = self.interval(data["theta_deg"], "theta_deg", 180.0, "deg")
        threshold = self.number(
            data.get("rsd_threshold_percent", 20.0),
            "rsd_threshold_percent",
            0.0,
            1000.0,
            lo_open=True,
            unit="%",
        )
        space = SearchSpace(**lengths, theta_deg=theta, rsd_threshold_percent=threshold)
        if space.size > MAX_CANDIDATES:
            raise self.fail(
                "", f"{space.size} candidates: too many; accepted: at most {MAX_CANDIDATES}"
            )
        return space


def parse_space(text: str, source: str = "<string>") -> SearchSpace:
    reader = _SpaceReader(source)
    return reader.space(reader.loads(text))


def load_space(path: str | Path) -> SearchSpace:
    return parse_space(read_text(path, "space", SpaceError), source=str(path))


STEP_GRAIN_MM = DEFAULT_CELL_MM / 2.0
"""A scaled space steps in whole half-cells of the TOI's grid [mm]: the TOI counts cells of
:data:`~mjhand.metrics.opposability.DEFAULT_CELL_MM`, and bases whose offsets from that grid
repeat share one swept thumb volume, so a base costs what it costs on the child hand. With
the child's 1 mm steps scaled as they are (1.58 mm for a 190 mm hand) every base has its own
offset and the TOI costs about 15 times as much (``benchmarks/search.py``)."""


def default_space(spec: HandSpec) -> SearchSpace:
    """The default space, scaled by the ratio of ``spec``'s hand length to the child hand's,
    its steps in whole :data:`STEP_GRAIN_MM`."""
    space = load_space(DEFAULT_SPACE)
    factor = hand_length_mm(spec) / CHILD_LENGTH_MM
    return space if abs(factor - 1.0) < 1e-9 else space.scaled(factor, STEP_GRAIN_MM)
