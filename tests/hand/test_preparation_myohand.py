"""MyoHand (myo-sim, the ``human`` extra) through its shipped description, on a few targets.

The full comparison is ``mjhand compare --hand child_hand --hand myohand`` and
``benchmarks/compare.py``; here, the properties every answer on it must have.
"""

import json

import mujoco
import numpy as np
import pytest

pytest.importorskip("myo_sim", reason="MyoHand needs the human extra: pip install '.[human]'")

from mjhand.hand.preparation import prepared
from mjhand.metrics.ik import ContactIK
from mjhand.metrics.kapandji import run_kapandji
from mjhand.model.contacts import collision_pairs, pair_distances
from tests.conftest import assert_replays

TARGETS = ["index_pip", "index_dip", "index_tip"]
"""One finger (one seed grid: the test stays short): a crease the human model misses (its
verdict must hold too), a crease and a pad it reaches."""


@pytest.fixture(scope="module")
def myohand():
    return prepared("myohand")


@pytest.fixture(scope="module")
def ik(myohand):
    """One contact IK for the module: its seed tables (a few seconds) are built once."""
    return ContactIK(myohand.model)


@pytest.fixture(scope="module")
def result(myohand, ik):
    return run_kapandji(myohand.model, targets=TARGETS, ik=ik)


def test_the_description_maps_the_human_hand(myohand):
    """23 joints, 7 of them held still; every mapped name and target exists; nothing of the
    hand overlaps at ``home`` (so a penetration in a pose is the pose's)."""
    model = myohand.model
    assert model.njnt == 23
    assert len(myohand.description.fixed) == 7
    assert myohand.renamed["mcp2_flexion_r"] == "index_mcp"
    assert myohand.renamed["distal_thumb_r"] == "thumb_distal"
    data = mujoco.MjData(model)
    data.qpos[:] = myohand.home()
    mujoco.mj_forward(model, data)
    pairs = collision_pairs(model)
    assert len(pairs) > 100
    assert pair_distances(model, data, pairs, 0.05).min() > 0.0


def test_every_answer_passes_an_independent_replay(myohand, result):
    """Each answer's JSON joint values, replayed in a fresh MjData with ``mj_forward``: the
    pulp-to-target distance and the deepest of every geom pair MuJoCo considers equal the
    reported ones, the joints are inside their ranges, the held joints where the description
    holds them, and the verdict follows those figures.

    Mutation checked: the replay with the IP joint left at home (as a coupled hand's JSON
    would have it) moves the pulp by millimetres and fails the distance check.
    """
    model = myohand.model
    pairs = collision_pairs(model)
    rows = json.loads(json.dumps(result.as_dict()))["targets"]
    assert [f"{r['finger']}_{r['position']}" for r in rows] == TARGETS
    for row in rows:
        assert_replays(myohand, row, result.settings.tol_mm, result.settings.eps_mm, pairs)


def test_the_index_pad_and_dip_crease_are_reached(result):
    """A human reaches them, and so does the model (``benchmarks/compare.py``): a failure
    here is a regression of the description or of the solver, not a property of the hand.

    Mutation checked: the pulp on the nail side (pulp_mm mirrored through the distal
    capsule's axis) fails it.
    """
    reached = {f"{t.finger}_{t.position}": t.reached for t in result.targets}
    assert reached["index_tip"] and reached["index_dip"]


def test_the_gestures_that_map_are_pose_checked(myohand, ik):
    """The gestures whose joints map get the pose checks ("ok": the thumb pulp on the index
    pad, the others extended, reachable); a free finger's state (extended, flexed, an
    angle) is given to its three joints; gestures written in mjhand's thumb angles outside
    the human ranges say why they do not map, in one line.

    Mutation checked: the state given to the MCP alone leaves the ring's PIP and DIP at 0.
    """
    from mjhand.gestures import Gesture, GestureSolver, map_library

    gestures, unmapped = map_library(myohand.model)
    assert "ok" in gestures
    assert "outside the joint range" in unmapped["pointing"]
    assert "\n" not in unmapped["pointing"]
    solver = GestureSolver(myohand.model, dynamic=False, ik=ik)
    check = solver.check(gestures["ok"])
    assert check.reachable, check.failures
    assert check.dynamic == {"skipped": True}
    states = {"index": "extended", "middle": "extended", "ring": "flexed", "little": 45.0}
    thumb = {"cmc_abd": 0.0, "cmc_flex": 0.0, "mcp": 0.0}
    q = solver.pose(Gesture("curl", "", states, thumb, None))
    model = myohand.model
    for finger, deg in (("index", 0.0), ("ring", 90.0), ("little", 45.0)):
        for joint in ("mcp", "pip", "dip"):
            value = np.degrees(q[model.joint(f"{finger}_{joint}").qposadr[0]])
            assert value == pytest.approx(deg, abs=1e-3)  # MyoHand: 1.5708 rad
