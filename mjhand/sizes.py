"""The hand sizes finger placement accepts, kept apart from it so that the command line
checks ``--length`` and ``--breadth`` without importing MuJoCo."""

LENGTH_RANGE_MM = (70.0, 400.0)
"""Accepted hand lengths, wrist to middle fingertip [mm]: a toddler's hand to twice an
adult's. They catch unit slips (5 mm, 5 m), not designs. Below about 66 mm the links get too
close for the 1 mm clearance :func:`mjhand.model.build_model` asks of its home pose."""

BREADTH_RANGE_MM = (25.0, 200.0)
"""Accepted hand breadths across the MCP joints [mm]."""

RATIO_RANGE = (0.3, 0.5)
"""Accepted breadth / length ratios. Human hands are about 0.40 to 0.50; the paper's child
hand is 63.2 / 127.5 = 0.496. Wider hands put the scaled link widths so close along each
finger that :func:`mjhand.model.build_model` finds no home pose 1 mm clear of contact."""
