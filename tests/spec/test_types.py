"""The spec's frozen dataclasses: a spec cannot change, and moves its thumb base by copy."""

import pytest

from mjhand.errors import SpecError


def test_spec_is_frozen(spec):
    with pytest.raises(AttributeError):
        spec.name = "other"


def test_with_thumb_base(spec):
    moved = spec.with_thumb_base(10, 0, -4, 40)
    assert moved.thumb.base_mm == (10.0, 0.0, -4.0) and moved.thumb.theta_z_deg == 40
    assert moved.fingers == spec.fingers
    with pytest.raises(SpecError, match="theta_z"):
        spec.with_thumb_base(10, 0, -4, float("nan"))
