"""What the Kapandji test (:mod:`mjhand.metrics.kapandji`) reports: per target the pose the
contact IK found and MuJoCo's verdict on it (:class:`TargetResult`, with the paper's own
sphere check, :class:`PaperCriterion`), and for the whole test the 16 targets, the clinical
positions and the score (:class:`KapandjiResult`: its JSON and the table a person reads).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from mjhand.spec import ThumbBase
from mjhand.units import mm_from_m, rad_from_deg


@dataclass(frozen=True)
class TargetResult:
    finger: str
    position: str
    """``mcp``, ``pip``, ``dip``, ``tip``, or a clinical site name."""
    reached: bool
    error_mm: float
    min_distance_mm: float
    closest_pair: tuple[str, str]
    q: np.ndarray
    """The whole pose [rad], qpos order."""
    q_thumb_deg: tuple[float, float, float]
    """cmc_abd, cmc_flex, mcp (the IP follows the MCP)."""
    q_finger_deg: float
    """The opposed finger's MCP (PIP and DIP follow)."""
    iterations: int
    seconds: float
    paper: PaperCriterion | None = None
    """The paper's own criterion at this pose (None for the clinical-only positions)."""
    joints_deg: dict[str, float] | None = None
    """The moving chains' joints (thumb, then the opposed finger) [deg]: with a hand whose
    joints are free (a described human hand) the fields above do not fix the pose."""

    @property
    def site(self) -> str:
        """The target's name (a site, or a crease computed by :mod:`mjhand.metrics.targets`)."""
        if self.position.endswith("_target"):
            return self.position
        return f"{self.finger}_{self.position}_target"

    def as_dict(self) -> dict:
        out = {
            "finger": self.finger,
            "position": self.position,
            "reached": self.reached,
            "error_mm": round(self.error_mm, 4),
            "min_distance_mm": round(self.min_distance_mm, 4),
            "closest_pair": list(self.closest_pair),
            "q_thumb_deg": [round(v, 4) for v in self.q_thumb_deg],
            "q_finger_deg": round(self.q_finger_deg, 4),
            "iterations": self.iterations,
        }
        if self.paper is not None:
            out["paper_criterion"] = self.paper.as_dict()
        if self.joints_deg is not None:
            out["joints_deg"] = {j: round(v, 4) for j, v in self.joints_deg.items()}
        return out


class PaperCriterion(NamedTuple):
    """The paper's check (design-method.md 5a): the pulp on the target and the thumb-tip
    sphere (r_t) at least r_t + r_f - eps from the finger's sphere (r_f) at the target.

    The thumb-tip sphere is the distal end cap's; a finger's is its distal end cap's at the
    tip, and at a joint the joint's width (the thicker of the links meeting there) around
    the joint centre. Lengths in [mm].
    """

    passed: bool
    sphere_distance_mm: float
    required_mm: float

    def as_dict(self) -> dict:
        return {
            "passed": self.passed,
            "sphere_distance_mm": round(self.sphere_distance_mm, 4),
            "required_mm": round(self.required_mm, 4),
        }


@dataclass(frozen=True)
class KapandjiSettings:
    """What a Kapandji verdict depends on besides the hand.

    Attributes:
        tol_mm: largest accepted pulp-to-target distance [mm].
        eps_mm: largest accepted penetration of a thumb geom into the hand [mm].
        seed: seeds the random IK starts; the same seed gives the same result.
    """

    tol_mm: float = 1.0
    eps_mm: float = 0.5
    seed: int = 0


@dataclass(frozen=True)
class KapandjiResult:
    thumb_base: ThumbBase | None
    targets: tuple[TargetResult, ...]
    clinical: tuple[tuple[int, TargetResult], ...]
    """(Kapandji position, its result) for positions 1..10."""
    settings: KapandjiSettings

    @property
    def reached(self) -> int:
        return sum(t.reached for t in self.targets)

    @property
    def paper_reached(self) -> int:
        """Targets that pass the paper's own (sphere) criterion."""
        return sum(t.paper is not None and t.paper.passed for t in self.targets)

    @property
    def passed(self) -> bool:
        return self.reached == len(self.targets) > 0

    @property
    def kapandji_score(self) -> int:
        score = 0
        for position, result in self.clinical:
            if not result.reached:
                break
            score = position
        return score

    def as_dict(self) -> dict:
        base = self.thumb_base
        return {
            "thumb_base": None if base is None else base.as_dict(),
            "tol_mm": self.settings.tol_mm,
            "eps_mm": self.settings.eps_mm,
            "seed": self.settings.seed,
            "targets": [t.as_dict() for t in self.targets],
            "reached": self.reached,
            "passed": self.passed,
            "kapandji_score": self.kapandji_score,
            "paper_criterion_reached": self.paper_reached,
            "clinical_positions": [
                {
                    "position": p,
                    "site": r.site,
                    "reached": r.reached,
                    "error_mm": round(r.error_mm, 4),
                    "min_distance_mm": round(r.min_distance_mm, 4),
                }
                for p, r in self.clinical
            ],
        }

    def table(self) -> str:
        """The 16-row table a person reads, then the clinical positions."""
        lines = [
            f"{'finger':7s} {'target':6s} {'reached':7s} {'error mm':>9s} {'min dist mm':>11s} "
            f"{'paper':>5s} {'thumb abd/flex/mcp deg':>23s} {'finger deg':>10s} {'iters':>5s}"
        ]
        for t in self.targets:
            thumb = "/".join(f"{v:.1f}" for v in t.q_thumb_deg)
            paper = "-" if t.paper is None else ("yes" if t.paper.passed else "NO")
            lines.append(
                f"{t.finger:7s} {t.position:6s} {'yes' if t.reached else 'NO':7s} "
                f"{t.error_mm:9.2f} {t.min_distance_mm:11.2f} {paper:>5s} {thumb:>23s} "
                f"{t.q_finger_deg:10.1f} {t.iterations:5d}"
            )
        tol, eps = self.settings.tol_mm, self.settings.eps_mm
        lines.append(
            f"reached {self.reached}/{len(self.targets)} (error <= {tol:g} mm, "
            f"min distance >= -{eps:g} mm): {'PASSED' if self.passed else 'FAILED'}; "
            f"paper criterion {self.paper_reached}/{len(self.targets)}"
        )
        unreached = [f"{t.site} ({t.error_mm:.2f} mm)" for t in self.targets if not t.reached]
        if unreached:
            lines.append("not reached: " + ", ".join(unreached))
        if self.clinical:
            cells = [
                f"{p} {'yes' if r.reached else 'NO'} ({r.error_mm:.2f} mm)"
                for p, r in self.clinical
            ]
            lines.append(
                f"clinical Kapandji score {self.kapandji_score}/10; positions: " + ", ".join(cells)
            )
        return "\n".join(lines)


def replay(model, home: np.ndarray, row: dict, pairs: list) -> tuple[np.ndarray, float, float]:
    """One answer of a Kapandji JSON (a ``targets`` row) replayed from its joint values on
    ``home`` in a fresh ``MjData`` with ``mj_forward``: (its qpos, the pulp-to-target
    distance [mm], the deepest of ``pairs`` [mm]), for a reader to set beside the reported
    ``error_mm`` and ``min_distance_mm``."""
    import mujoco

    from mjhand.metrics.targets import target_point
    from mjhand.model.contacts import pair_distances

    q = home.copy()
    for joint, value in row["joints_deg"].items():
        q[model.joint(joint).qposadr[0]] = rad_from_deg(value)
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    target = target_point(model, f"{row['finger']}_{row['position']}_target")
    error = np.linalg.norm(data.site("thumb_pulp").xpos - target.position(model, data))
    deepest = pair_distances(model, data, pairs, 0.05).min()
    return q, mm_from_m(float(error)), mm_from_m(float(deepest))
