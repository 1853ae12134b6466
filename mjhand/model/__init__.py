"""The hand model: a :class:`~mjhand.spec.HandSpec` made a MuJoCo model.

:mod:`~mjhand.model.geometry` derives the hand's geometry in SI units, which both the numpy
forward kinematics (:mod:`~mjhand.model.kinematics`) and the MJCF writer
(:mod:`~mjhand.model.mjcf`) read; :mod:`~mjhand.model.home` finds its collision-free ``home``
pose, :mod:`~mjhand.model.palm` the palm's prisms and its first web space;
:mod:`~mjhand.model.scene` is the backdrop every
scene shares, :mod:`~mjhand.model.contacts` the geom pairs and their distances,
:mod:`~mjhand.model.compiled` a compiled model's couplings and palm bodies, and
:mod:`~mjhand.model.stability` whether a simulation can still be trusted.
"""

from mjhand.model.compiled import joint_couplings, palm_bodies
from mjhand.model.geometry import HandGeometry, hand_geometry
from mjhand.model.home import (
    HOME_CLEARANCE_MM,
    HOME_STEP_DEG,
    home_configuration,
    thumb_probe,
)
from mjhand.model.mjcf import (
    CAMERAS,
    CONTACT_SITES,
    HAND_FILE,
    SCENE_FILE,
    TIMESTEP,
    HandModel,
    build_model,
    model_root,
    scene_xml,
    xml_text,
)

__all__ = [
    "CAMERAS",
    "CONTACT_SITES",
    "HAND_FILE",
    "HOME_CLEARANCE_MM",
    "HOME_STEP_DEG",
    "SCENE_FILE",
    "TIMESTEP",
    "HandGeometry",
    "HandModel",
    "build_model",
    "hand_geometry",
    "home_configuration",
    "joint_couplings",
    "model_root",
    "palm_bodies",
    "scene_xml",
    "thumb_probe",
    "xml_text",
]
