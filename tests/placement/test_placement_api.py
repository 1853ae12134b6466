"""The package's public API: what the rest of mjhand imports from ``mjhand.placement``."""

import mjhand.placement


def test_the_package_exports_its_api():
    """Every name of ``__all__`` is there, including those the CLI, design and search use."""
    for name in mjhand.placement.__all__:
        assert getattr(mjhand.placement, name) is not None
    used = ("check_sizes", "hand_length_mm", "place_fingers", "placement_table", "write_placement")
    assert set(used) <= set(mjhand.placement.__all__)
