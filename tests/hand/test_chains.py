"""The description format for real hands, on a synthetic hand built here with MjSpec (no
extra needed): a thumb of five joints on five bodies (one held fixed), fingers on knuckle
bodies whose abduction joints are held, a model coupling tendon kept, and the pulp as a
point or a site. Its targets are the same whichever way its bodies are named."""

import mujoco
import numpy as np
import pytest

from mjhand.errors import HandError
from mjhand.hand.description import parse_description
from mjhand.hand.preparation import prepare
from mjhand.metrics.targets import target_point
from mjhand.model.compiled import joint_couplings
from mjhand.names import FINGERS

FINGER_Y = (0.027, 0.009, -0.009, -0.027)
LENGTHS = (0.040, 0.025, 0.022)
RADII = (0.008, 0.007, 0.006)
PULP = (0.004, 0.0, -0.004)
"""The pulp in the thumb's distal body [m]: given as a point or as a site."""


def _names(scheme: str) -> dict[str, str]:
    """Body, joint and geom names of the synthetic hand under one naming ``scheme``:
    ``plain`` (a robot's own names) or ``crossed`` (mjhand's names on the wrong parts, the
    index and little swapped, so that renaming must go through temporary names)."""
    n = {"palm": "palm", "palm_geom": "palm_box"}
    for k, f in enumerate(FINGERS):
        other = FINGERS[3 - k] if scheme == "crossed" else None
        n[f"{f}_knuckle"] = f"k{k}" if other is None else f"{other}_knuckle_body"
        n[f"{f}_abd"] = f"k{k}_abd" if other is None else f"{other}_spread"
        for i, link in enumerate(("proximal", "middle", "distal")):
            n[f"{f}_{link}"] = f"f{k}_l{i}" if other is None else f"{other}_{link}"
            n[f"{f}_{link}_j"] = (
                f"f{k}_j{i}" if other is None else f"{other}_{'mcp pip dip'.split()[i]}"
            )
            n[f"{f}_{link}_g"] = f"f{k}_c{i}" if other is None else f"{other}_{link}_collision"
    for i in range(5):
        n[f"t{i}"] = f"th{i}" if scheme == "plain" else f"thumb_part_{4 - i}"
        n[f"t{i}_j"] = f"THJ{4 - i}" if scheme == "plain" else f"thumb_axis_{i}"
        n[f"t{i}_g"] = f"C_th{i}" if scheme == "plain" else f"thumb_shell_{i}"
    if scheme == "crossed":
        n["palm"] = "hand_base"
    return n


def _spec(n: dict[str, str]) -> mujoco.MjSpec:
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    palm = spec.worldbody.add_body(name=n["palm"], pos=[0, 0, 0.3])
    palm.add_geom(
        name=n["palm_geom"],
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.045, 0.04, 0.01],
        pos=[0.04, 0, 0],
    )
    capsule = mujoco.mjtGeom.mjGEOM_CAPSULE
    hinge = dict(type=mujoco.mjtJoint.mjJNT_HINGE, limited=True, armature=0.001, damping=0.05)
    for k, f in enumerate(FINGERS):
        knuckle = palm.add_body(name=n[f"{f}_knuckle"], pos=[0.09, FINGER_Y[k], 0])
        knuckle.add_joint(name=n[f"{f}_abd"], axis=[0, 0, 1], range=[-0.3, 0.3], **hinge)
        knuckle.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.004], contype=0, conaffinity=0)
        parent, at = knuckle, [0.0, 0, 0]
        for i, link in enumerate(("proximal", "middle", "distal")):
            body = parent.add_body(name=n[f"{f}_{link}"], pos=at)
            body.add_joint(name=n[f"{f}_{link}_j"], axis=[0, 1, 0], range=[0, 1.57], **hinge)
            body.add_geom(
                name=n[f"{f}_{link}_g"],
                type=capsule,
                size=[RADII[i], 0, 0],
                fromto=[0, 0, 0, LENGTHS[i], 0, 0],
            )
            parent, at = body, [LENGTHS[i], 0, 0]
    # Five bodies, one joint each: base rotation, abduction, a hub (held), MCP, IP.
    axes = ([1, 0, 0], [0, 0, 1], [0, 1, 0], [0, 1, 0], [0, 1, 0])
    ranges = ([-1, 1], [0, 1.3], [-0.26, 0.26], [-0.5, 0.5], [-1.5, 0])
    offsets = ([0.02, 0.035, -0.012], [0, 0, 0], [0.035, 0, 0], [0, 0, 0], [0.03, 0, 0])
    parent = palm
    for i in range(5):
        body = parent.add_body(name=n[f"t{i}"], pos=offsets[i])
        if i == 0:
            body.quat = [0.9239, 0, 0, 0.3827]
        body.add_joint(name=n[f"t{i}_j"], axis=axes[i], range=ranges[i], **hinge)
        length = {1: 0.035, 3: 0.03, 4: 0.022}.get(i)
        if length is not None:
            body.add_geom(
                name=n[f"t{i}_g"],
                type=capsule,
                size=[0.009, 0, 0],
                fromto=[0, 0, 0, length, 0, 0],
            )
        else:
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.004], contype=0, conaffinity=0)
        if i == 4:
            body.add_site(name="pad_site", pos=PULP)
        parent = body
    # The model's own coupling: the DIP follows the PIP (coefficients of opposite signs).
    tendon = spec.add_tendon(name="couple_index", limited=True, range=[-0.001, 0.001])
    tendon.wrap_joint(n["index_distal_j"], 0.007)
    tendon.wrap_joint(n["index_middle_j"], -0.008)
    return spec


def _description(n: dict[str, str], model: str, pulp: str, extra: str = "") -> str:
    fixed = [n[f"{f}_abd"] for f in FINGERS] + [n["t2_j"]]
    lines = [f'name = "synthetic"\n[source]\nmodel = "{model}"', "[fixed]"]
    lines += [f'"{j}" = 0.0' for j in fixed]
    lines += ["[palm]", f'body = "{n["palm"]}"', "x = [1, 0, 0]", "y = [0, 1, 0]"]
    lines += ["[fingers]", 'motion = "free"']
    for f in FINGERS:
        links = ("proximal", "middle", "distal")
        lines += [
            f"[fingers.{f}]",
            "joints = [" + ", ".join(f'"{n[f"{f}_{b}_j"]}"' for b in links) + "]",
            "bodies = [" + ", ".join(f'"{n[f"{f}_{b}"]}"' for b in links) + "]",
            "collision = [" + ", ".join(f'"{n[f"{f}_{b}_g"]}"' for b in links) + "]",
        ]
    lines += [
        "[thumb]",
        "joints = [" + ", ".join(f'"{n[f"t{i}_j"]}"' for i in (0, 1, 3, 4)) + "]",
        "bodies = [" + ", ".join(f'"{n[f"t{i}"]}"' for i in (1, 3, 4)) + "]",
        "collision = [" + ", ".join(f'"{n[f"t{i}_g"]}"' for i in (1, 3, 4)) + "]",
        pulp,
        "[couplings]",
        'tendons = ["couple_index"]',
        extra,
    ]
    return "\n".join(lines) + "\n"


def _prepared(tmp_path, scheme: str, pulp: str, text_edit=lambda t: t):
    n = _names(scheme)
    (tmp_path / f"{scheme}.xml").write_text(_spec(n).to_xml())
    text = text_edit(_description(n, f"{scheme}.xml", pulp))
    return prepare(parse_description(text, f"{scheme}.toml", tmp_path))


POINT = "pulp_mm = [" + ", ".join(f"{v * 1e3:g}" for v in PULP) + "]"


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    folder = tmp_path_factory.mktemp("chains")
    return (
        _prepared(folder, "plain", POINT),
        _prepared(folder, "crossed", 'pulp_site = "pad_site"'),
    )


def test_the_targets_do_not_depend_on_the_names(both):
    """The two namings (one with mjhand's names on the wrong parts, the pulp a point in one
    and a site in the other) give the same target sites and creases to 1e-12 m, in the same
    frame, and the same hand frame.

    Mutation checked: the pulp_mm point placed 1 % off (mjhand.hand.sites.add_targets) fails
    the pulp."""
    a, b = (h.model for h in both)
    names = [
        "thumb_pulp",
        "thumb_tip",
        "palm_crease_target",
        "index_middle_lateral_target",
        *(f"{f}_{p}" for f in FINGERS for p in ("mcp_target", "tip_target", "tip")),
    ]
    for name in names:
        np.testing.assert_allclose(a.site(name).pos, b.site(name).pos, atol=1e-12, err_msg=name)
        assert (
            a.body(a.site_bodyid[a.site(name).id]).name
            == b.body(b.site_bodyid[b.site(name).id]).name
        )
    np.testing.assert_allclose(a.body("palm").pos, b.body("palm").pos, atol=1e-12)
    da, db = mujoco.MjData(a), mujoco.MjData(b)
    for q in (0.3, 1.1):
        for model, data, hand in ((a, da, both[0]), (b, db, both[1])):
            data.qpos[:] = hand.home()
            for f in FINGERS:
                for j in ("mcp", "pip", "dip"):
                    data.qpos[model.joint(f"{f}_{j}").qposadr[0]] = q
            mujoco.mj_kinematics(model, data)
        for f in FINGERS:
            for j in ("pip", "dip"):
                pa = target_point(a, f"{f}_{j}_target").position(a, da)
                pb = target_point(b, f"{f}_{j}_target").position(b, db)
                np.testing.assert_allclose(pa, pb, atol=1e-12)


def test_a_five_joint_thumb_maps_four_and_holds_the_hub(both):
    """The thumb's four mapped joints take mjhand's names on three links across five bodies;
    the hub stays under its own name, held at 0 by home; the model's coupling tendon becomes
    the index DIP -> PIP coupling at its coefficients' ratio (0.007 / 0.008)."""
    hand = both[0]
    model = hand.model
    assert [
        model.body(model.jnt_bodyid[model.joint(f"thumb_{j}").id]).name
        for j in ("cmc_abd", "cmc_flex", "mcp", "ip")
    ] == ["th0", "thumb_metacarpal", "thumb_proximal", "thumb_distal"]
    assert hand.home()[model.joint("THJ2").qposadr[0]] == 0.0
    pip, dip = (model.joint(f"index_{j}").qposadr[0] for j in ("pip", "dip"))
    assert [(int(f), int(ld)) for f, ld, _ in joint_couplings(model)] == [(pip, dip)]
    assert joint_couplings(model)[0][2] == pytest.approx(0.007 / 0.008, abs=1e-15)


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            lambda t: t.replace('"THJ2" = 0.0\n', ""),
            "joint 'THJ2' moves 'th2', on thumb's path from the palm, and is not in thumb.joints",
        ),
        (
            lambda t: t.replace('"k0_abd" = 0.0\n', ""),
            "joint 'k0_abd' moves 'k0', on fingers.index's path",
        ),
        (
            lambda t: t.replace(
                'joints = ["THJ4", "THJ3", "THJ1", "THJ0"]',
                'joints = ["THJ4", "THJ1", "THJ3", "THJ0"]',
            ),
            "thumb.joints[1] = 'THJ1' moves body 'th3'; accepted: a joint of a body after 'palm', "
            "up to 'th1'",
        ),
        (
            lambda t: t.replace('tendons = ["couple_index"]', 'tendons = ["T_none"]'),
            "couplings.tendons: 'T_none': the model has no tendon of that name",
        ),
    ],
)
def test_a_chain_off_its_path_is_one_line(tmp_path, edit, message):
    """A joint on a chain's path neither mapped nor held, a thumb joint out of order, or a
    coupling tendon the model lacks: one line naming it and what is accepted.

    Mutation checked: dropping the unmapped-joint check in renaming._check_path lets the
    first two cases through."""
    with pytest.raises(HandError) as err:
        _prepared(tmp_path, "plain", POINT, edit)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_the_chain_kinematics_cross_the_hub_body(both):
    """The TOI's and the seeds' forward kinematics (``body_frames`` over ``chain_path``) of
    the five-body thumb equal MuJoCo's at random in-range angles, the hub held at 0.

    Mutation checked: the links alone (the hub and base bodies skipped, as before) put the
    distal link tens of mm off."""
    from mjhand.metrics.seeds import body_frames, chain_path
    from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS

    hand = both[0]
    model = hand.model
    joints = [model.joint(j).id for j in CHAIN_JOINTS["thumb"]]
    links = [model.body(b).id for b in CHAIN_BODIES["thumb"]]
    path = chain_path(model, [int(model.jnt_bodyid[j]) for j in joints] + links)
    assert [model.body(b).name for b in path] == [
        "th0",
        "thumb_metacarpal",
        "th2",
        "thumb_proximal",
        "thumb_distal",
    ]
    rng = np.random.default_rng(0)
    q = np.array([rng.uniform(*model.jnt_range[j], 8) for j in joints]).T
    frames = body_frames(model, path, joints, q)
    data = mujoco.MjData(model)
    parent = int(model.body_parentid[path[0]])
    for row, values in enumerate(q):
        data.qpos[:] = hand.home()
        data.qpos[model.jnt_qposadr[joints]] = values
        mujoco.mj_kinematics(model, data)
        rot = data.xmat[parent].reshape(3, 3)
        want = (data.xpos[links[-1]] - data.xpos[parent]) @ rot
        np.testing.assert_allclose(frames[links[-1]][1][row], want, atol=1e-12)
