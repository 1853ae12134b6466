"""Exceptions raised by mjhand.

Every error a user can cause derives from :class:`MjhandError`; its message is one line
that names the bad field, the bad value and what is accepted. The CLI prints that line and
exits with the error's :attr:`~MjhandError.exit_status`: 2 for bad input, 1 for an
environment that failed (:class:`OutputError`).
"""

from __future__ import annotations


class MjhandError(Exception):
    """Root of every error mjhand raises on bad input or an unusable environment."""

    exit_status = 2


class SpecError(MjhandError):
    """A hand specification is malformed or out of range."""


class ModelError(MjhandError):
    """A model file does not follow mjhand's naming scheme or does not compile."""


class HomePoseError(MjhandError):
    """A hand has no collision-free ``home`` pose: its fingers touch at rest (``fingers``:
    the closest pair of geoms and their distance [mm]), or its thumb, on its base, cannot
    clear them (``fingers`` is None). A property of the design, not a broken model file."""

    def __init__(self, message: str, fingers: tuple[str, str, float] | None = None):
        super().__init__(message)
        self.fingers = fingers


class RenderError(MjhandError):
    """Off-screen rendering is unavailable or was asked for something that does not exist."""


class OutputError(MjhandError):
    """An output cannot be written: a full disk, a read-only or missing place, a path under
    a regular file. An environment fault, not bad input."""

    exit_status = 1

    def __init__(self, message: str, reason: str = ""):
        super().__init__(message)
        self.reason = reason or message


class HandError(MjhandError):
    """A hand description is malformed, or names what its model does not have."""


class PlacementError(MjhandError):
    """Bad input to finger placement, or a hand the method cannot place."""


class SpaceError(MjhandError):
    """A search space file is malformed."""


class GestureError(MjhandError):
    """A gesture or sequence file is malformed."""


class JournalError(MjhandError):
    """An output folder holds the journal of another search, or one that cannot be read."""


class BusyError(MjhandError):
    """Another run holds the output folder."""


def check_name(kind: str, name: str, accepted, error: type[MjhandError] = MjhandError) -> None:
    """Raise ``error`` with "<kind> '<name>' does not exist; accepted: ..." unless ``name`` is
    one of ``accepted``."""
    if name not in accepted:
        raise error(f"{kind} {name!r} does not exist; accepted: {', '.join(accepted)}")
