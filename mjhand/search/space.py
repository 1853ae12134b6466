"""The search space: the candidate thumb bases, read from TOML.

A space gives each of x, y, z [mm] and theta [deg] an interval (min, max, step) and the
sigma_r threshold a kept base must stay under; its candidates are the grid of every
combination. :func:`default_space` is mjhand's: the palm's thenar region measured on the hand
itself, by the rules of ``mjhand/data/spaces/default.toml``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mjhand import data as shipped
from mjhand.config import Reader, read_text
from mjhand.errors import SpaceError
from mjhand.metrics.opposability import DEFAULT_CELL_MM
from mjhand.model.geometry import hand_geometry
from mjhand.paper import CHILD_LENGTH_MM
from mjhand.placement import hand_length_mm
from mjhand.spec import HandSpec
from mjhand.units import mm_from_m

DEFAULT_SPACE = shipped.path("spaces", "default")
AXES = ("x_mm", "y_mm", "z_mm", "theta_deg")
MAX_CANDIDATES = 2_000_000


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
"""A hand of another length steps in whole half-cells of the TOI's grid [mm]: the TOI counts
cells of :data:`~mjhand.metrics.opposability.DEFAULT_CELL_MM`, and bases whose offsets from
that grid repeat share one swept thumb volume, so a base costs what it costs on the child
hand. With the child's 1 mm steps scaled as they are (1.58 mm for a 190 mm hand) every base
has its own offset and the TOI costs about 15 times as much (``benchmarks/search.py``)."""


@dataclass(frozen=True)
class SpaceRules:
    """How :func:`default_space` measures the space on a hand (``spaces/default.toml``):
    fractions of the middle MCP's x and of the index base's y, the step for a hand of the
    paper's length, theta and the sigma_r threshold as written."""

    x_fraction: tuple[float, float]
    y_fraction: tuple[float, float]
    step_mm: float
    theta_deg: Interval
    rsd_threshold_percent: float


class _RulesReader(_SpaceReader):
    def rules(self, data: dict) -> SpaceRules:
        keys = ("x_fraction", "y_fraction", "step_mm", "theta_deg", "rsd_threshold_percent")
        self.table(data, "", keys)

        def pair(key: str) -> tuple[float, float]:
            lo, hi = self.vector(data[key], key, 2, 1.0, "fraction")
            if lo > hi:
                raise self.fail(key, f" = {data[key]!r}: min > max; accepted: min <= max")
            return lo, hi

        return SpaceRules(
            x_fraction=pair("x_fraction"),
            y_fraction=pair("y_fraction"),
            step_mm=self.number(data["step_mm"], "step_mm", 0.0, 50.0, lo_open=True, unit="mm"),
            theta_deg=self.interval(data["theta_deg"], "theta_deg", 180.0, "deg"),
            rsd_threshold_percent=self.number(
                data["rsd_threshold_percent"],
                "rsd_threshold_percent",
                0.0,
                1000.0,
                lo_open=True,
                unit="%",
            ),
        )


def default_space(spec: HandSpec) -> SearchSpace:
    """mjhand's space for ``spec``, measured on the hand (``spaces/default.toml`` says how):
    x over the proximal part of the palm, y about the index side of the middle finger's
    axis, z from the fully flexed fingertips' plane up to the finger base plane. The step is
    the rules' for the paper's hand length, scaled to this hand's and rounded up to whole
    :data:`STEP_GRAIN_MM`; the bounds lie on the grid (nearest step, z's floor outward)."""
    reader = _RulesReader(str(DEFAULT_SPACE))
    rules = reader.rules(reader.loads(read_text(DEFAULT_SPACE, "space", SpaceError)))
    factor = hand_length_mm(spec) / CHILD_LENGTH_MM
    step = rules.step_mm
    if abs(factor - 1.0) > 1e-9:
        step = max(1, math.ceil(step * factor / STEP_GRAIN_MM - 1e-9)) * STEP_GRAIN_MM
    middle = next(f for f in spec.fingers if f.name == "middle").base_mm
    index = next(f for f in spec.fingers if f.name == "index").base_mm
    plane = mm_from_m(hand_geometry(spec).fingertip_plane)

    def interval(lo: float, hi: float) -> Interval:
        return Interval(step * round(lo / step), step * round(hi / step), step)

    x = interval(*(middle[0] * f for f in rules.x_fraction))
    y = interval(*((index[1] - middle[1]) * f for f in rules.y_fraction))
    z = Interval(step * math.floor(min(plane, 0.0) / step + 1e-9), 0.0, step)
    return SearchSpace(x, y, z, rules.theta_deg, rules.rsd_threshold_percent)
