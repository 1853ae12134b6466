"""The hook grasp (a mug carried by its handle), placed on each hand from its geometry.

A scenario whose ``[object_pose]`` says ``place = "hook"`` gives its fingers' states (the
hooking fingers open, then closed; a straight finger whose back the object rests on; the
thumb parked) but not where the object sits. :func:`resolve_hook` measures it on the hand:

- the hooking fingers are those the closing flexes (its target above the preshape's); the
  bar of the object's handle (its geom ``handle_bar``) lies across them :data:`REACH` of
  their mean proximal length beyond their mean MCP, where their proximal and middle
  phalanges curl round it;
- the body's wall :data:`BACK_GAP` off the backs of the fingers that slide under it (the
  hooking ones and those that stay straight, close target 0: one rests its back on it),
  beyond their proximal links' dorsal surfaces;
- across the hand, centred on the hooking and the straight fingers' MCPs.

Lengths in [m].
"""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np

from mjhand.grasp.objects import object_xml
from mjhand.grasp.scenario import Scenario
from mjhand.model import HandModel
from mjhand.names import FINGERS
from mjhand.units import m_from_mm

REACH = 0.6
"""The handle's bar this fraction of the hooking fingers' proximal length beyond their MCPs
(the child hand: 16.8 mm, where its typed pose had it)."""
BACK_GAP = 0.0015
"""Between the object's wall and the backs of the fingers that slide under it [m] (the
child hand's typed pose had 1.5 mm over its middle finger)."""


def resolve_hook(s: Scenario, hand: HandModel) -> Scenario:
    """``s`` with the object's centre placed on ``hand`` (see the module docstring) when its
    ``place`` is ``"hook"``; unchanged otherwise."""
    if s.place != "hook":
        return s
    fingers = {f.name: f for f in hand.geometry.spec.fingers}
    hooking = [f for f in FINGERS if s.close[f] > s.preshape[f]]
    straight = [f for f in FINGERS if s.close[f] <= 0.0]
    model = mujoco.MjModel.from_xml_string(object_xml(s.object))
    bar = model.geom_pos[model.geom("handle_bar").id]
    body = model.geom("collision")
    radius, half = float(body.size[0]), float(body.size[1])

    def base(f: str) -> np.ndarray:
        return m_from_mm(np.array(fingers[f].base_mm))

    R = s.R_hand_object
    bar_offset = R @ bar  # from the object's centre to the bar, hand frame
    reach = np.mean([m_from_mm(fingers[f].length_mm.proximal) for f in hooking])
    x = np.mean([base(f)[0] for f in hooking]) + REACH * reach
    under = (*hooking, *straight)
    y = np.mean([base(f)[1] for f in under])
    backs = [base(f)[2] + m_from_mm(fingers[f].width_mm.proximal) / 2 for f in under]
    # The body's near side (its extent toward the palm, along hand z) just off those backs.
    axis_z = abs(R[2, 2])
    extent = radius * np.sqrt(max(0.0, 1.0 - axis_z**2)) + half * axis_z
    centre = np.array([x - bar_offset[0], y - bar_offset[1], max(backs) + BACK_GAP + extent])
    return replace(s, p_hand_object=centre, place=None)
