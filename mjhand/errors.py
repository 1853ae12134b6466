"""Exceptions raised by mjhand.

Every error a user can cause derives from :class:`MjhandError`; its message is one line
that names the bad field, the bad value and what is accepted. The CLI prints that line and
exits with status 2.
"""

from __future__ import annotations


class MjhandError(Exception):
    """Root of every error mjhand raises on bad input or an unusable environment."""


class SpecError(MjhandError):
    """A hand specification is malformed or out of range."""


class ModelError(MjhandError):
    """A model file does not follow mjhand's naming scheme or does not compile."""


class RenderError(MjhandError):
    """Off-screen rendering is unavailable or was asked for something that does not exist."""
