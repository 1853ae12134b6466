"""The grasp package's exceptions: one line each, as every :class:`~mjhand.errors.MjhandError`.

:class:`GraspError` is bad input (a scenario file, a value of a check); :class:`PinchError`
is a grasp the hand cannot make, which :func:`~mjhand.grasp.check.check_grasp` reports as a
failed grasp with its reason.
"""

from __future__ import annotations

from mjhand.errors import MjhandError


class GraspError(MjhandError):
    """A grasp scenario or a grasp check was asked for with bad values."""


class PinchError(MjhandError):
    """No pose of the hand makes the pinch (or the power grasp)."""
