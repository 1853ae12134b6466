"""The backdrop every scene shares: headlight, skybox, checker floor and a directional light.

One builder, :func:`add_backdrop`, writes it into an ``mjcf`` root for both the model's
Menagerie-style ``scene.xml`` and the grasp arena; a :class:`Backdrop` holds what the two
choose differently (the grasp arena's floor is larger and finer, its light lower).
"""

from __future__ import annotations

from dataclasses import dataclass

from dm_control import mjcf


@dataclass(frozen=True)
class Backdrop:
    """What a scene's backdrop looks like. Lengths in [m]."""

    material: str
    """Name of the floor's texture and material."""
    texrepeat: tuple[float, float]
    texuniform: bool
    reflectance: float
    sky_bottom: tuple[float, float, float]
    """The skybox gradient's lower colour (the upper one is always sky blue)."""
    headlight_ambient: float
    light_pos: tuple[float, float, float]
    light_dir: tuple[float, float, float]
    floor_size: tuple[float, float, float]
    skybox_name: str | None = None
    light_name: str | None = None


MODEL_BACKDROP = Backdrop(
    material="groundplane",
    texrepeat=(5.0, 5.0),
    texuniform=True,
    reflectance=0.2,
    sky_bottom=(0.0, 0.0, 0.0),
    headlight_ambient=0.3,
    light_pos=(0.0, -0.4, 1.2),
    light_dir=(0.0, 0.3, -1.0),
    floor_size=(0.0, 0.0, 0.05),
    skybox_name="skybox",
    light_name="sun",
)
"""The model's ``scene.xml``: an infinite floor under the hand on its stand."""

GRASP_BACKDROP = Backdrop(
    material="grid",
    texrepeat=(8.0, 8.0),
    texuniform=False,
    reflectance=0.1,
    sky_bottom=(0.05, 0.1, 0.15),
    headlight_ambient=0.35,
    light_pos=(0.3, -0.6, 1.0),
    light_dir=(-0.3, 0.6, -1.0),
    floor_size=(1.0, 1.0, 0.05),
    skybox_name="sky",
    light_name="key",
)
"""The grasp arena: a 2 m floor around the pedestal, lit from the front right."""


def add_backdrop(root: mjcf.RootElement, backdrop: Backdrop) -> None:
    """Add ``backdrop``'s headlight, skybox, floor texture and material, light and floor
    (a plane geom named ``floor``) to ``root``."""
    b = backdrop
    root.visual.headlight.ambient = [b.headlight_ambient] * 3
    root.visual.headlight.diffuse = [0.6, 0.6, 0.6]
    root.visual.headlight.specular = [0.0, 0.0, 0.0]
    root.asset.add(
        "texture",
        name=b.skybox_name,
        type="skybox",
        builtin="gradient",
        rgb1=[0.3, 0.5, 0.7],
        rgb2=list(b.sky_bottom),
        width=512,
        height=3072,
    )
    root.asset.add(
        "texture",
        name=b.material,
        type="2d",
        builtin="checker",
        rgb1=[0.2, 0.3, 0.4],
        rgb2=[0.1, 0.2, 0.3],
        width=300,
        height=300,
        mark="edge",
        markrgb=[0.8, 0.8, 0.8],
    )
    root.asset.add(
        "material",
        name=b.material,
        texture=b.material,
        texrepeat=list(b.texrepeat),
        reflectance=b.reflectance,
        **({"texuniform": True} if b.texuniform else {}),
    )
    root.worldbody.add(
        "light",
        name=b.light_name,
        pos=list(b.light_pos),
        dir=list(b.light_dir),
        directional=True,
    )
    root.worldbody.add(
        "geom", name="floor", type="plane", size=list(b.floor_size), material=b.material
    )
