"""What a compiled model says of its own structure, for any hand that follows mjhand's names
(built, or described by :mod:`mjhand.hand`): the couplings its equality constraints hold
(:func:`joint_couplings`) and the bodies welded to its palm (:func:`palm_bodies`)."""

from __future__ import annotations

import mujoco


def joint_couplings(model: mujoco.MjModel) -> list[tuple[int, int, float]]:
    """(follower qpos address, leader qpos address, ratio) of every coupling of the model."""
    out = []
    for i in range(model.neq):
        if model.eq_type[i] == mujoco.mjtEq.mjEQ_JOINT:
            follower, leader = model.eq_obj1id[i], model.eq_obj2id[i]
            out.append(
                (model.jnt_qposadr[follower], model.jnt_qposadr[leader], model.eq_data[i, 1])
            )
        elif model.eq_type[i] == mujoco.mjtEq.mjEQ_TENDON:
            # A fixed tendon c_l * q_leader + c_f * q_follower (c_l > 0 > c_f) held at zero
            # length: q_follower = -c_l / c_f * q_leader (mjhand's own: c_f = -1).
            tendon = model.eq_obj1id[i]
            adr, num = model.tendon_adr[tendon], model.tendon_num[tendon]
            joints = model.wrap_objid[adr : adr + num]
            coefs = model.wrap_prm[adr : adr + num]
            (leader, c_leader), (follower, c_follower) = sorted(
                zip(joints, coefs, strict=True), key=lambda jc: jc[1] < 0
            )
            ratio = c_leader / -c_follower
            out.append((model.jnt_qposadr[follower], model.jnt_qposadr[leader], ratio))
    return out


def palm_bodies(model: mujoco.MjModel) -> set[int]:
    """The body ``palm`` and the bodies rigidly attached to it (no joint between), below the
    world: a described hand's palm of several bones (metacarpals, carpals), or the body an
    added ``palm`` frame hangs from. For mjhand's hands, the palm alone."""
    palm = model.body("palm").id
    weld, parent = model.body_weldid, model.body_parentid
    top = palm
    while parent[top] != 0 and weld[parent[top]] == weld[palm]:
        top = int(parent[top])

    def below_top(b: int) -> bool:
        while b != 0 and b != top:
            b = int(parent[b])
        return b == top

    return {b for b in range(1, model.nbody) if weld[b] == weld[palm] and below_top(b)}
