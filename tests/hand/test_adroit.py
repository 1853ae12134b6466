"""Adroit (the Shadow hand of gymnasium-robotics, the ``robots`` extra) through its shipped
description: a thumb of five bodies, knuckle bodies, the model's coupling tendons, and every
Kapandji answer replayed independently. Skipped, with the reason, without the extra."""

import json

import mujoco
import numpy as np
import pytest

from mjhand.model.compiled import joint_couplings
from mjhand.model.contacts import collision_pairs, pair_distances
from mjhand.names import TARGETS
from tests.conftest import assert_replays


def test_the_description_maps_the_shadow_hand(adroit):
    """24 joints, 8 held (wrist, knuckles, little metacarpal, thumb hub); the thumb's four
    mapped joints on three links of its five bodies; each finger's DIP coupled to its PIP
    at the tendon's ratio; 24 position actuators kept; nothing overlaps at ``home``."""
    model = adroit.model
    assert model.njnt == 24 and model.nu == 24
    assert len(adroit.description.fixed) == 8
    assert adroit.renamed["THJ1"] == "thumb_mcp" and adroit.renamed["thmiddle"] == "thumb_proximal"
    assert model.body(model.jnt_bodyid[model.joint("thumb_cmc_abd").id]).name == "thbase"
    ratios = [round(r, 12) for _, _, r in joint_couplings(model)]
    assert ratios == [round(0.00705 / 0.00805, 12)] * 4
    data = mujoco.MjData(model)
    data.qpos[:] = adroit.home()
    mujoco.mj_forward(model, data)
    assert pair_distances(model, data, collision_pairs(model), 0.05).min() > 0.0


def test_all_targets_and_clinical_positions_are_reported(adroit_kapandji):
    """All 16 targets and the 10 clinical positions, each with its verdict and figures."""
    result = json.loads(json.dumps(adroit_kapandji.as_dict()))
    assert [f"{r['finger']}_{r['position']}" for r in result["targets"]] == list(TARGETS)
    assert [p["position"] for p in result["clinical_positions"]] == list(range(1, 11))
    assert result["reached"] == sum(r["reached"] for r in result["targets"])


def test_every_answer_passes_an_independent_replay(adroit, adroit_kapandji):
    """Each of the 16 answers' JSON joint values, replayed in a fresh MjData with
    ``mj_forward`` (``conftest.assert_replays``: distance, deepest pair, ranges, held
    joints, verdict), and each DIP on its coupling.

    Mutation checked: replaying without the DIPs (the coupling's follower left at home)
    breaks the coupling check at the first flexed finger (index PIP)."""
    model = adroit.model
    pairs = collision_pairs(model)
    couplings = joint_couplings(model)
    for row in json.loads(json.dumps(adroit_kapandji.as_dict()))["targets"]:
        settings = adroit_kapandji.settings
        q = assert_replays(adroit, row, settings.tol_mm, settings.eps_mm, pairs)
        for follower, leader, ratio in couplings:
            assert q[follower] == pytest.approx(ratio * q[leader], abs=np.radians(2e-4))


def test_a_curled_adroit_finger_curls_all_its_joints_and_the_thumb_out_gestures_mean_it(adroit):
    """A gesture's finger state goes to the joints that follow no other: Adroit's MCP and DIP
    (its PIP follows the DIP by its own tendon), so a fist's fingers read curled (bend >= 120
    deg); the European one, solved on Adroit's thumb by its meaning, passes every pose and
    meaning check. Mutation checked: setting the MCP alone (the old rule for a finger whose
    PIP follows a joint) leaves the fingers bent 90 deg and fails."""
    from mjhand.gestures import GestureSolver, map_library

    solver = GestureSolver(adroit.model, dynamic=False)
    gestures, _ = map_library(adroit.model)
    check = solver.check(gestures["count_eu_1"])
    assert check.reachable, check.failures
    bends = check.kinematic["meaning"]["finger_bend_deg"]
    assert min(bends.values()) >= 120.0, bends
    assert check.kinematic["meaning"]["thumb_outside_mm"] > 15.0
