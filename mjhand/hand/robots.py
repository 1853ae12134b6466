"""Robot hands that other projects publish, as ``MjSpec`` loaders for hand descriptions.

:func:`adroit_spec` is the Shadow Dexterous Hand of Adroit (Kumar et al., DAPG), whose MJCF
ships with ``gymnasium-robotics`` (MIT; ``pip install 'mjhand[robots]'``):
``gymnasium_robotics/envs/assets/adroit_hand/``. The files are read from the installed
package without importing it (importing it registers every Gymnasium environment).
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import mujoco

ADROIT_FOLDER = ("envs", "assets", "adroit_hand")
"""Where gymnasium-robotics keeps the Adroit MJCF, under its package folder."""


def adroit_folder() -> Path:
    """The installed ``adroit_hand`` asset folder; ImportError when the package is missing."""
    found = importlib.util.find_spec("gymnasium_robotics")
    if found is None or not found.submodule_search_locations:
        raise ImportError("gymnasium_robotics")
    return Path(next(iter(found.submodule_search_locations))).joinpath(*ADROIT_FOLDER)


def adroit_spec() -> mujoco.MjSpec:
    """The Adroit hand (wrist, palm, five fingers; 24 joints, 24 position actuators) on a
    fixed forearm, as an ``MjSpec``: ``adroit_assets.xml`` (defaults, meshes, contact pairs,
    tendons, actuators, sensors) and ``adroit_model.xml`` (the bodies) as the Adroit tasks
    include them, without the tasks' arm joints, table and objects."""
    folder = adroit_folder()

    def body(name: str) -> str:
        text = (folder / name).read_text(encoding="utf-8")
        return re.sub(r"</?mujocoinclude>", "", text)

    assets = body("adroit_assets.xml")
    # The asset file names its mesh and texture folders relative to itself.
    assets = assets.replace("meshdir='resources/meshes/'", f"meshdir='{folder}/resources/meshes/'")
    assets = assets.replace(
        "texturedir='resources/textures/'", f"texturedir='{folder}/resources/textures/'"
    )
    xml = (
        '<mujoco model="adroit">'
        + assets
        + '<worldbody><body name="forearm" pos="0 0 0">'
        + '<inertial pos="0 0 0.29" mass="4" diaginertia="0.01 0.01 0.0075"/>'
        + body("adroit_model.xml")
        + "</body></worldbody></mujoco>"
    )
    return mujoco.MjSpec.from_string(xml)
