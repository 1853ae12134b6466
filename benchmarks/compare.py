"""mjhand's child hand beside MyoHand (the human reference), and why the human model misses.

Run: python benchmarks/compare.py [--out DIR] [--why]   (needs the human extra, myo-sim)

Prints the side-by-side table of ``mjhand compare`` and each hand's times (it writes
``DIR/compare.md``, ``compare.json`` and a contact sheet per hand, default ``out/compare``),
then replays every answer from its JSON joint values in a fresh ``MjData``.
``--why`` then measures, for every target MyoHand misses, three causes apart:

- target definition: how far the target lies from the finger's own collision surface
  (negative: inside it; deeper than eps, no pulp can touch it), at 0, 45 and 90 deg;
- contact geometry: the same test with the thumb colliding with nothing (pure reach);
- joint ranges: the same test with every thumb range widened by 30 deg each side.
"""

from __future__ import annotations

import argparse
import copy
import time
from pathlib import Path

import mujoco
import numpy as np

import mjhand  # noqa: F401  (GL back end before mujoco)
from mjhand.hand import prepared
from mjhand.hand.compare import compare_hands, markdown
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.targets import target_point
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, FINGER_JOINTS


def _capsule_depth(model, data, point, geoms) -> float:
    """Signed distance from ``point`` to the nearest capsule of ``geoms`` [m]."""
    best = np.inf
    for g in geoms:
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_CAPSULE:
            continue
        axis = data.geom_xmat[g].reshape(3, 3)[:, 2]
        half, radius = model.geom_size[g, 1], model.geom_size[g, 0]
        a, b = data.geom_xpos[g] - half * axis, data.geom_xpos[g] + half * axis
        t = np.clip((point - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
        best = min(best, float(np.linalg.norm(point - (a + t * (b - a))) - radius))
    return best


def target_depths(hand, name: str) -> list[float]:
    """The target's distance to its finger's capsules at 0, 45, 90 deg on every joint [mm]."""
    model, data = hand.model, mujoco.MjData(hand.model)
    finger = name.split("_")[0]
    geoms = [
        g
        for g in range(model.ngeom)
        if model.body(model.geom_bodyid[g]).name in CHAIN_BODIES[finger]
        and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]
    point = target_point(model, f"{name}_target")
    out = []
    for deg in (0.0, 45.0, 90.0):
        q = hand.home()
        for j in FINGER_JOINTS:
            q[model.joint(f"{finger}_{j}").qposadr[0]] = np.radians(deg)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        out.append(_capsule_depth(model, data, point.position(model, data), geoms) * 1e3)
    return out


def why(hand, missed: list[str]) -> None:
    print(f"\nwhy {hand.name} misses {len(missed)} targets")
    no_contact = copy.deepcopy(hand.model)
    for g in range(no_contact.ngeom):
        if no_contact.body(no_contact.geom_bodyid[g]).name in CHAIN_BODIES["thumb"]:
            no_contact.geom_contype[g] = no_contact.geom_conaffinity[g] = 0
    wide = copy.deepcopy(hand.model)
    for joint in CHAIN_JOINTS["thumb"]:
        wide.jnt_range[wide.joint(joint).id] += np.radians([-30.0, 30.0])
    runs = {}
    for label, model in (("as is", hand.model), ("no contact", no_contact), ("wide", wide)):
        began = time.perf_counter()
        runs[label] = {
            f"{t.finger}_{t.position}": t for t in run_kapandji(model, targets=missed).targets
        }
        print(f"  {label}: {time.perf_counter() - began:.1f} s")
    print(
        f"{'target':11s} {'depth mm @0/45/90 deg':>22s} {'as is mm':>9s} {'no contact':>11s} "
        f"{'thumb +-30 deg':>15s}  thumb joints at a limit (as is)"
    )
    model = hand.model
    for name in missed:
        depth = "/".join(f"{d:+.1f}" for d in target_depths(hand, name))
        cells = []
        for label in ("as is", "no contact", "wide"):
            t = runs[label][name]
            cells.append(f"{t.error_mm:.2f}{'' if not t.reached else ' ok'}")
        t = runs["as is"][name]
        limits = []
        for joint in CHAIN_JOINTS["thumb"]:
            lo, hi = np.degrees(model.jnt_range[model.joint(joint).id])
            value = t.joints_deg[joint]
            if min(abs(value - lo), abs(value - hi)) < 0.5:
                limits.append(f"{joint}={value:.1f}")
        print(
            f"{name:11s} {depth:>22s} {cells[0]:>9s} {cells[1]:>11s} {cells[2]:>15s}  "
            + (", ".join(limits) or "-")
        )


def replay(hand, kapandji: dict) -> tuple[int, float, float, int]:
    """Every answer of a Kapandji JSON replayed from its joint values in a fresh MjData with
    mj_forward: (answers, largest error and distance differences [mm], verdict mismatches)."""
    from mjhand.metrics.kapandji_results import replay as replay_answer
    from mjhand.model.contacts import collision_pairs

    model = hand.model
    pairs = collision_pairs(model)
    d_error = d_distance = 0.0
    mismatches = 0
    for row in kapandji["targets"]:
        _, error, deepest = replay_answer(model, hand.home(), row, pairs)
        d_error = max(d_error, abs(error - row["error_mm"]))
        d_distance = max(d_distance, abs(deepest - row["min_distance_mm"]))
        reached = error <= kapandji["tol_mm"] and deepest >= -kapandji["eps_mm"]
        mismatches += reached != row["reached"]
    return len(kapandji["targets"]), d_error, d_distance, mismatches


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("out/compare"))
    parser.add_argument("--why", action="store_true")
    args = parser.parse_args()
    began = time.perf_counter()
    figures = compare_hands(["child_hand", "myohand"], args.out)
    print(markdown(figures))
    print(f"compare: {time.perf_counter() - began:.1f} s (prepare, tests, renders)")
    for fig in figures:
        n, d_error, d_distance, mismatches = replay(prepared(fig.name), fig.kapandji)
        print(
            f"{fig.name}: {n} answers replayed in a fresh MjData: error within {d_error:.4f} mm, "
            f"deepest pair within {d_distance:.4f} mm, {mismatches} verdicts differ"
        )
    if args.why:
        human = figures[1].kapandji["targets"]
        missed = [f"{t['finger']}_{t['position']}" for t in human if not t["reached"]]
        why(prepared("myohand"), missed)


if __name__ == "__main__":
    main()
