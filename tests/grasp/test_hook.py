"""The mug's place on each hand (:mod:`mjhand.grasp.hook`): the handle's bar across the
hooking fingers, the wall just off the backs of the fingers that slide under it."""

import numpy as np
import pytest

from mjhand.grasp.hook import BACK_GAP, REACH, resolve_hook
from mjhand.grasp.scenario import load_scenario
from mjhand.model import build_model


def _measures(hand):
    s = resolve_hook(load_scenario("mug"), hand)
    fingers = {f.name: f for f in hand.geometry.spec.fingers}
    three = ("index", "middle", "ring")
    bar = s.p_hand_object + s.R_hand_object @ np.array([0.070, 0.0, 0.0])
    wall = s.p_hand_object[2] - 0.040  # the mug stands along hand y: its near line
    backs = max((fingers[f].base_mm[2] + fingers[f].width_mm.proximal / 2) / 1e3 for f in three)
    mcp = np.mean([fingers[f].base_mm[0] for f in ("index", "middle")]) / 1e3
    proximal = np.mean([fingers[f].length_mm.proximal for f in ("index", "middle")]) / 1e3
    return s, bar, wall, backs, mcp, proximal


@pytest.mark.parametrize("which", ["child", "adult"])
def test_the_mug_sits_on_the_hooking_fingers_of_each_hand(which, hand, adult):
    """On the child hand and on a 180 x 80 mm hand: the bar lies across the index and middle
    0.6 of their proximal length beyond their MCPs, the wall 1.5 mm above the highest back
    of the three fingers. On the child hand that is the pose it was typed with, within 1.5 mm.
    The child's typed centre would put a 180 x 80 mm hand's bar 33 mm short of its place
    (x 76 against 109 mm)."""
    h = hand if which == "child" else build_model(adult.spec)
    s, bar, wall, backs, mcp, proximal = _measures(h)
    assert s.place is None and s.p_hand_object is not None
    assert bar[0] == pytest.approx(mcp + REACH * proximal, abs=1e-6)
    assert wall == pytest.approx(backs + BACK_GAP, abs=1e-6)
    if which == "child":
        assert np.abs(s.p_hand_object - np.array([0.076, -0.001, 0.049])).max() < 0.0015
