"""mjhand's own hands as hand descriptions: their ``hand.toml`` and their loader.

mjhand's own names map onto themselves: :func:`description_text` is the description
``mjhand build`` writes beside ``hand.xml`` (and the shipped ``child_hand.toml``), and
:func:`spec_model` the loader that builds one of mjhand's hands from its spec
(the shipped loader ``mjhand``: ``loader = "mjhand"``).
"""

from __future__ import annotations

import mujoco

from mjhand.names import FINGER_JOINTS, FINGER_LINKS, FINGERS, THUMB_JOINTS, THUMB_LINKS


def spec_model(spec: str = "child_hand") -> mujoco.MjSpec:
    """The scene of one of mjhand's own hands as an ``MjSpec``: a built-in spec's name or a
    spec TOML (the loader of the shipped ``child_hand`` description)."""
    from mjhand.model import HAND_FILE, build_model
    from mjhand.spec import builtin_spec, builtin_spec_names, load_hand_spec

    hand = build_model(builtin_spec(spec) if spec in builtin_spec_names() else load_hand_spec(spec))
    return mujoco.MjSpec.from_string(hand.scene_xml, include={HAND_FILE: hand.hand_xml.encode()})


def description_text(name: str, model_file: str | None = None) -> str:
    """The description of one of mjhand's own hands, whose names map onto themselves: its
    model file (``mjhand build`` writes ``scene.xml`` beside it), else the built-in spec
    ``name`` built on the fly."""
    source = (
        [f'model = "{model_file}"']
        if model_file
        else [
            'loader = "mjhand"',
            f'args = ["{name}"]',
        ]
    )
    lines = [
        f"# The hand description of {name}: mjhand's own names map onto themselves, so the",
        "# tests read it as they read the model (mjhand kapandji --hand, mjhand compare).",
        f'name = "{name}"',
        'side = "right"',
        "",
        "[source]",
        *source,
        "",
        "[palm]",
        'body = "palm"',
        "",
        "[fingers]",
        'motion = "coupled"',
    ]
    for f in FINGERS:
        lines += [
            "",
            f"[fingers.{f}]",
            "joints = [" + ", ".join(f'"{f}_{j}"' for j in FINGER_JOINTS) + "]",
            "bodies = [" + ", ".join(f'"{f}_{b}"' for b in FINGER_LINKS) + "]",
            "collision = [" + ", ".join(f'"{f}_{b}_collision"' for b in FINGER_LINKS) + "]",
        ]
    lines += [
        "",
        "[thumb]",
        "joints = [" + ", ".join(f'"thumb_{j}"' for j in THUMB_JOINTS) + "]",
        "bodies = [" + ", ".join(f'"thumb_{b}"' for b in THUMB_LINKS) + "]",
        "collision = [" + ", ".join(f'"thumb_{b}_collision"' for b in THUMB_LINKS) + "]",
        'pulp_site = "thumb_pulp"',
        "",
    ]
    return "\n".join(lines)
