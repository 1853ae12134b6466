"""The one vocabulary: the names of fingers, links, joints, actuators, Kapandji positions and
search methods, and the MJCF names built from them. Every module that speaks of a finger or a
joint by name takes it from here."""

FINGERS = ("index", "middle", "ring", "little")
"""The four long fingers, radial to ulnar."""
FINGER_LINKS = ("proximal", "middle", "distal")
FINGER_JOINTS = ("mcp", "pip", "dip")
THUMB_LINKS = ("metacarpal", "proximal", "distal")
THUMB_JOINTS = ("cmc_abd", "cmc_flex", "mcp", "ip")
CMC_ORDERS = ("abd_flex", "flex_abd")
"""Which of the thumb's two CMC hinges (one body) turns first, nearer the wrist:
``abd_flex`` (the abduction hinge, then the flexion hinge it carries) or ``flex_abd``."""
ACTUATOR_NAMES = ("index", "middle", "ring", "little", "thumb_abd", "thumb_flex", "thumb_curl")
"""The seven position actuators, one a DoF."""

POSITIONS = ("mcp", "pip", "dip", "tip")
"""Kapandji positions along a finger, proximal to distal."""
CREASE_JOINTS = ("pip", "dip")
"""Joints whose target is a crease; ``mcp`` and ``tip`` targets are sites."""
TARGETS = tuple(f"{f}_{p}" for f in FINGERS for p in POSITIONS)
"""The 16 Kapandji targets, ``index_mcp`` ... ``little_tip``."""

CHAIN_JOINTS = {
    **{f: tuple(f"{f}_{j}" for j in FINGER_JOINTS) for f in FINGERS},
    "thumb": tuple(f"thumb_{j}" for j in THUMB_JOINTS),
}
"""MJCF joint names of each chain, proximal to distal."""
CHAIN_BODIES = {
    **{f: tuple(f"{f}_{link}" for link in FINGER_LINKS) for f in FINGERS},
    "thumb": tuple(f"thumb_{link}" for link in THUMB_LINKS),
}
"""MJCF body names of each chain's links, proximal to distal."""
PULP = "thumb_pulp"
"""The site on the thumb's distal pad that Kapandji targets are reached with."""
SEARCH_METHODS = ("grid", "de")
"""The thumb-base search's methods (``mjhand search --method``): ``grid``, every base of the
space (:func:`mjhand.search.run_search`), or ``de``, differential evolution over its box
(:func:`mjhand.search.optimiser.run_optimiser`)."""
