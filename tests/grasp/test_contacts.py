"""Which side of a thumb link presses on the object."""

import numpy as np
import pytest

from mjhand.grasp.contacts import contact_side
from mjhand.model.geometry import rot_z


@pytest.mark.parametrize(
    "normal, side",
    [
        ([0.0, 0.0, -1.0], "palmar"),  # straight onto the pad side
        ([0.0, 0.0, 1.0], "dorsal"),  # the back of the link
        ([0.0, 1.0, 0.0], "lateral"),  # a flank
        ([0.0, 0.7, -0.71], "palmar"),  # 45 deg round from the palmar side
        ([0.0, 0.87, -0.5], "lateral"),  # 60.1 deg round
        ([0.0, -0.9, 0.4], "lateral"),  # 66 deg from the back
        ([0.0, -0.5, 0.87], "dorsal"),
        ([0.94, 0.0, -0.34], "palmar"),  # the pulp on the end cap, 70 deg toward the tip
        ([1.0, 0.0, -0.05], "lateral"),  # the very end of the tip faces neither way
    ],
)
def test_contact_side_rule(normal, side):
    """Seen along the link (x), a normal within 60 deg of the palmar direction is palmar,
    within 60 deg of its opposite dorsal, else lateral; within 15 deg of the axis, lateral."""
    palmar = np.array([0.0, 0.0, -1.0])
    assert contact_side(np.array(normal), np.eye(3), palmar) == side
    # The same contact seen in a turned link: the rule works in the link's own frame.
    R = rot_z(0.7) @ np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    assert contact_side(R @ np.array(normal), R, palmar) == side
