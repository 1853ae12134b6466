"""Any MuJoCo hand under mjhand's names, so that the Kapandji test, the TOI and the gestures
run on it: a TOML hand description (:mod:`mjhand.hand.description`) maps an MJCF file or a
named loader's ``MjSpec`` (:mod:`mjhand.hand.loaders`, :mod:`mjhand.hand.source`) onto
mjhand's joints and bodies (:mod:`mjhand.hand.renaming`), places the targets by mjhand's
rules (:mod:`mjhand.hand.sites`) and compiles it (:func:`prepare`, :class:`PreparedHand`).
mjhand's own hands describe themselves (:mod:`mjhand.hand.own`); ``mjhand compare`` is
:mod:`mjhand.hand.compare`.
"""

from mjhand.errors import HandError
from mjhand.hand.description import (
    DESCRIPTION_FILE,
    MOTIONS,
    SIDES,
    Chain,
    Exclusion,
    HandDescription,
    builtin_names,
    load_description,
    parse_description,
    resolve,
)
from mjhand.hand.loaders import ENTRY_POINTS, LOADERS, Loader
from mjhand.hand.own import description_text, spec_model
from mjhand.hand.preparation import PreparedHand, prepare, prepared
from mjhand.hand.source import load_mjspec

__all__ = [
    "DESCRIPTION_FILE",
    "ENTRY_POINTS",
    "LOADERS",
    "MOTIONS",
    "SIDES",
    "Chain",
    "Exclusion",
    "HandDescription",
    "HandError",
    "Loader",
    "PreparedHand",
    "builtin_names",
    "description_text",
    "load_description",
    "load_mjspec",
    "parse_description",
    "prepare",
    "prepared",
    "resolve",
    "spec_model",
]
