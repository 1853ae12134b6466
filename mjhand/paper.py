"""The paper's figures and tables: Cerruti et al., "Design method for an anthropomorphic hand
able to gesture and grasp", ICRA 2015, as ``shared/design-method.md`` restates them. The
method's modules read them from here; the report prints them beside what mjhand measured."""

PAPER_BASES = {
    "index": ((59.3, 18.1, -1.8), 7.03),
    "middle": ((60.5, 0.0, 0.0), 0.0),
    "ring": ((56.1, -17.2, -2.7), -5.1),
    "little": ((46.1, -31.1, -6.8), -7.27),
}
"""Design-method section 4: finger base (x, y, z) [mm] and orientation about z [deg]."""

BUCHHOLZ_FRACTIONS = {
    # finger: (middle phalanx, distal phalanx) as fractions of the hand length (design-method
    # section 3, after Buchholz, Armstrong and Goldstein 1992).
    "index": (0.143, 0.097),
    "middle": (0.170, 0.108),
    "ring": (0.165, 0.107),
    "little": (0.117, 0.093),
}
"""Published middle and distal phalanx lengths as fractions of the hand length.

The proximal phalanx fractions are not given in design-method.md; they are taken from the
child hand's own table, ``L_prox,i = child L_prox,i * length / child length`` [choice]: the
proximal links then keep the paper's proportions. (The child table is not itself Buchholz's:
its distal links are 0.12 to 0.14 of its length, against Buchholz's 0.093 to 0.108.)"""

CHILD_LENGTH_MM = 127.5
"""Wrist to extended middle fingertip of the child hand the default space was set for."""

PAPER = {
    "length_mm": 120.0,
    "mass_g_max": 600.0,
    "dofs": 7,
    "toi": 0.196,
    "finger_bases": {
        name: {"base_mm": list(base), "orientation_deg": angle}
        for name, (base, angle) in PAPER_BASES.items()
    },
    "thumb_base": {"x_mm": 12.0, "y_mm": 2.0, "z_mm": -5.0, "theta_deg": 45.0},
}
"""Cerruti et al. (ICRA 2015), as design-method.md restates them."""
