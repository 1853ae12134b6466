"""Hand specification: the proportions a designer gives mjhand, in the paper's units.

A spec is a TOML file (see ``mjhand/data/specs/child_hand.toml``, the built-in default) that
:func:`load_hand_spec` reads into a frozen :class:`HandSpec`. Lengths are in [mm], angles in
[deg], densities in [kg/m^3], masses in [g], torques in [N m]; :mod:`mjhand.units` turns them
into SI where the model is built. Every validation error is a
:class:`~mjhand.errors.SpecError` whose one-line message names the file, the field path, the
value and what is accepted.

:mod:`mjhand.spec.types` holds the frozen dataclasses, :mod:`mjhand.spec.reader` reads and
validates spec files, :mod:`mjhand.spec.writer` writes a spec back as TOML.
"""

from mjhand.spec.reader import (
    DEFAULT_SPEC,
    SpecReader,
    builtin_spec,
    builtin_spec_names,
    default_spec,
    load_hand_spec,
    parse_spec,
)
from mjhand.spec.types import (
    ActuatorSpec,
    FingerCoupling,
    FingerLinks,
    FingerRanges,
    FingerSpec,
    HandSpec,
    JointSpec,
    MaterialSpec,
    PalmSpec,
    Range,
    ThumbAxes,
    ThumbBase,
    ThumbLinks,
    ThumbRanges,
    ThumbSpec,
)
from mjhand.spec.writer import spec_text, spec_toml

__all__ = [
    "DEFAULT_SPEC",
    "ActuatorSpec",
    "FingerCoupling",
    "FingerLinks",
    "FingerRanges",
    "FingerSpec",
    "HandSpec",
    "JointSpec",
    "MaterialSpec",
    "PalmSpec",
    "Range",
    "SpecReader",
    "ThumbAxes",
    "ThumbBase",
    "ThumbLinks",
    "ThumbRanges",
    "ThumbSpec",
    "builtin_spec",
    "builtin_spec_names",
    "default_spec",
    "load_hand_spec",
    "parse_spec",
    "spec_text",
    "spec_toml",
]
