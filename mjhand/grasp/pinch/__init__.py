"""The pinches, solved on each hand: the pads a pinch presses with (:mod:`.pads`), a
precision pinch of two pads facing each other (:mod:`.precision`), a tripod on the thumb's pad
and two fingertips (:mod:`.tripod`), the refinement both share (:mod:`.refine`), and how far
the object stands from the rest of the hand (:mod:`.clearance`)."""

from mjhand.grasp.pinch.pads import Pinch
from mjhand.grasp.pinch.precision import solve_pinch
from mjhand.grasp.pinch.tripod import solve_tripod

__all__ = ["Pinch", "solve_pinch", "solve_tripod"]
