"""The reach screen is sound: its bound is below every real pulp-to-target distance."""

import numpy as np

from mjhand.metrics.targets import target_positions
from mjhand.model.geometry import hand_geometry
from mjhand.model.kinematics import expand_actuated, site_positions
from mjhand.names import TARGETS


def _closest_approach(spec, geometry, base, rng, samples=2000, rounds=8, tries=32):
    """Per target, the smallest pulp-to-target distance [mm] forward kinematics finds at
    ``base``: the best of ``samples`` random configurations, then ``rounds`` of random local
    search around each target's best (steps shrinking from an eighth of each range)."""
    moved = hand_geometry(spec.with_thumb_base(*base))
    lo = np.array([a.range[0] for a in geometry.actuators])
    hi = np.array([a.range[1] for a in geometry.actuators])

    def distances(u, names):
        q = expand_actuated(geometry, u)
        pulp = site_positions(moved, q, sites=("thumb_pulp",))["thumb_pulp"]
        targets = target_positions(moved, q, names)
        return np.stack([np.linalg.norm(pulp - targets[t], axis=1) for t in names], 1) * 1e3

    u = rng.uniform(lo, hi, size=(samples, len(lo)))
    d = distances(u, TARGETS)
    out = d.min(axis=0)
    for j, name in enumerate(TARGETS):
        best_u, step = u[d[:, j].argmin()], (hi - lo) / 8
        for _ in range(rounds):
            trial = np.clip(best_u + rng.normal(size=(tries, len(lo))) * step, lo, hi)
            near = distances(trial, (name,))[:, 0]
            if near.min() < out[j]:
                out[j], best_u = near.min(), trial[near.argmin()]
            step = step * 0.7
    return out


def test_the_screen_bound_is_below_every_real_distance(spec, reach_screen):
    """For random bases, the closest pulp-to-target approach forward kinematics finds (random
    joint values refined by a local search) is never below the screen's lower bound, and the
    bound is tight: the measured gap is 2.9 mm at the least and 4.4 mm at the median (the
    screen's slack, 2.6 to 3.5 mm plus the voxel diagonal, is most of it; the old check's
    400 random configurations left a median gap near 15 mm).

    Mutations checked: ``ReachScreen.bounds`` returning the bound 3 mm higher (slack less 3
    mm) fails the first assertion; 3.5 mm lower (slack doubled) fails the second.
    """
    geometry = hand_geometry(spec)
    screen = reach_screen
    rng = np.random.default_rng(7)
    bases = np.column_stack(
        [
            rng.uniform(-10, 30, 12),
            rng.uniform(-10, 20, 12),
            rng.uniform(-15, 5, 12),
            rng.uniform(0, 90, 12),
        ]
    )
    bounds = screen.bounds(bases)
    closest = np.array([_closest_approach(spec, geometry, base, rng) for base in bases])
    gap = closest - bounds
    assert gap.min() >= -1e-6, np.unravel_index(gap.argmin(), gap.shape)
    # ... and it is not vacuous: within a few mm of the closest approach found.
    assert np.median(gap) < 5.0, np.median(gap)
