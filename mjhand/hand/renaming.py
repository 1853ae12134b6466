"""A described hand's names mapped onto mjhand's: the mapping, its checks, the renaming.

The description's joints, bodies and per-link collision geoms take mjhand's names
(``index_mcp``, ``thumb_distal``, ``index_proximal_collision``, ...); every reference to
them follows (exclusions, equalities, actuators, fixed tendons, sensors). A name the
description gives that the model lacks, or a chain out of order, is one line
(:class:`mjhand.errors.HandError`).
"""

from __future__ import annotations

import mujoco

from mjhand.errors import HandError
from mjhand.hand.description import Chain, HandDescription
from mjhand.names import FINGER_JOINTS, FINGER_LINKS, THUMB_JOINTS, THUMB_LINKS


def name_map(d: HandDescription) -> dict[str, dict[str, str]]:
    """Source name -> mjhand name, per kind (``"joint"``, ``"body"``, ``"geom"``): the
    chains' joints and bodies, and their collision geoms as ``<mjhand body>_collision``."""
    joints: dict[str, str] = {}
    bodies: dict[str, str] = {}
    geoms: dict[str, str] = {}
    for finger, chain in d.fingers.items():
        joints.update(zip(chain.joints, (f"{finger}_{j}" for j in FINGER_JOINTS), strict=True))
        bodies.update(zip(chain.bodies, (f"{finger}_{b}" for b in FINGER_LINKS), strict=True))
    joints.update(zip(d.thumb.joints, (f"thumb_{j}" for j in THUMB_JOINTS), strict=True))
    bodies.update(zip(d.thumb.bodies, (f"thumb_{b}" for b in THUMB_LINKS), strict=True))
    if d.palm == "palm" and not own_palm_frame(d):
        # The model's own "palm" body is not mjhand's hand frame: the frame takes the name.
        bodies["palm"] = "palm_body"
    for chain in (*d.fingers.values(), d.thumb):
        if chain.collision is not None:
            for body, geom in zip(chain.bodies, chain.collision, strict=True):
                geoms[geom] = f"{bodies[body]}_collision"
    return {"joint": joints, "body": bodies, "geom": geoms}


def own_palm_frame(d: HandDescription) -> bool:
    """Whether the palm body is mjhand's hand frame itself: named ``palm``, with neither a
    wrist joint nor axes given (mjhand's own hands)."""
    return d.palm == "palm" and d.wrist_joint is None and d.palm_axes is None


def check_names(spec: mujoco.MjSpec, d: HandDescription, where: str) -> None:
    """Every name the description gives is the model's, each chain joint mapped once and
    none fixed, each a hinge moving its link in order; else one line (HandError)."""
    joints = {j.name for j in spec.joints}
    bodies = {b.name for b in spec.bodies}
    geoms = {g.name for g in spec.geoms}
    sites = {s.name for s in spec.sites}

    def need(names, have, path, what):
        for k, name in enumerate(names):
            if name not in have:
                raise HandError(
                    f"{where}: {path}[{k}] = {name!r}: the model has no {what} of that name"
                )

    for finger, chain in d.fingers.items():
        _check_chain(chain, f"fingers.{finger}", need, joints, bodies, geoms)
    _check_chain(d.thumb, "thumb", need, joints, bodies, geoms)
    need(list(d.fixed), joints, "fixed", "joint")
    need([d.palm], bodies, "palm.body", "body")
    if d.wrist_joint is not None:
        need([d.wrist_joint], joints, "palm.wrist_joint", "joint")
    if d.collision_geoms is not None:
        need(d.collision_geoms, geoms, "collision.geoms", "geom")
    for k, e in enumerate(d.exclusions):
        need(e.bodies, bodies, f"collision.exclude[{k}].bodies", "body")
    if d.thumb.pulp_site is not None:
        need([d.thumb.pulp_site], sites, "thumb.pulp_site", "site")
    mapped = [j for c in (*d.fingers.values(), d.thumb) for j in c.joints]
    for joint in d.fixed:
        if joint in mapped:
            raise HandError(f"{where}: fixed.{joint}: a finger or thumb joint; it cannot be fixed")
    for k, joint in enumerate(mapped):
        if mapped.index(joint) != k:
            raise HandError(f"{where}: joint {joint!r} is mapped twice; each joint once")
    by_name = {j.name: j for j in spec.joints}
    for chain, path in [(c, f"fingers.{f}") for f, c in d.fingers.items()] + [(d.thumb, "thumb")]:
        _check_path(spec, d, chain, path, by_name, where)


def _check_path(spec: mujoco.MjSpec, d: HandDescription, chain: Chain, path: str, by_name, where):
    """The chain's links descend from the palm in order, each mapped joint lies between the
    link before it and its own link (a finger's MCP between the palm and the proximal link,
    the thumb's two CMC joints between the palm and the metacarpal link), no joint above
    the one before it, and every other joint on the path from the palm to the distal link is
    held in ``[fixed]``."""
    parent = {b.name: b.parent.name for b in spec.bodies if b.name != "world"}
    walk = [chain.bodies[-1]]
    while walk[-1] != d.palm:
        if walk[-1] not in parent or parent[walk[-1]] == "world":
            raise HandError(
                f"{where}: {path}.bodies[{len(chain.bodies) - 1}] = {chain.bodies[-1]!r} "
                f"does not hang from the palm body {d.palm!r}; accepted: the palm's descendants"
            )
        walk.append(parent[walk[-1]])
    walk.reverse()  # palm first, then every body down to the distal link
    for k, link in enumerate(chain.bodies):
        if link not in walk or (k and walk.index(link) <= walk.index(chain.bodies[k - 1])):
            raise HandError(
                f"{where}: {path}.bodies[{k}] = {link!r} is not below {path}.bodies[{k - 1}] "
                f"on the path from {d.palm!r}; accepted: links in order, root first"
                if k
                else f"{where}: {path}.bodies[0] = {link!r} is not on the path from {d.palm!r} "
                f"to {chain.bodies[-1]!r}; accepted: links in order, root first"
            )
    # The link each joint moves: the first (a thumb's first two) on the first link.
    links = list(chain.bodies) if len(chain.joints) == 3 else [chain.bodies[0], *chain.bodies]
    last = 0
    for k, (joint, link) in enumerate(zip(chain.joints, links, strict=True)):
        home = by_name[joint].parent.name
        before = chain.bodies[chain.bodies.index(link) - 1] if link != chain.bodies[0] else d.palm
        lo, hi = walk.index(before), walk.index(link)
        at = walk.index(home) if home in walk else -1
        if not lo < at <= hi or at < last:
            raise HandError(
                f"{where}: {path}.joints[{k}] = {joint!r} moves body {home!r}; accepted: a "
                f"joint of a body after {before!r}, up to {link!r}, not above the joints before it "
                f"({path}.bodies in order, the thumb's first two before its first link)"
            )
        last = at
        if by_name[joint].type != mujoco.mjtJoint.mjJNT_HINGE:
            raise HandError(f"{where}: {path}.joints[{k}] = {joint!r}: accepted: hinges")
    held = set(chain.joints) | set(d.fixed)
    for joint in spec.joints:
        if joint.parent.name in walk[1:] and joint.name not in held:
            raise HandError(
                f"{where}: joint {joint.name!r} moves {joint.parent.name!r}, on {path}'s path "
                f"from the palm, and is not in {path}.joints; accepted: map it, or hold it in "
                "[fixed]"
            )


def _check_chain(chain: Chain, path: str, need, joints, bodies, geoms) -> None:
    need(chain.joints, joints, f"{path}.joints", "joint")
    need(chain.bodies, bodies, f"{path}.bodies", "body")
    if chain.collision is not None:
        need(chain.collision, geoms, f"{path}.collision", "geom")


def rename(spec: mujoco.MjSpec, renames: dict[str, dict[str, str]], where: str) -> None:
    """Rename joints, bodies and geoms, and every reference to them (exclusions, contact
    pairs, equalities, actuators, fixed tendons, sensors)."""
    changed = {k: {o: n for o, n in m.items() if o != n} for k, m in renames.items()}
    fixed_tendons = _fixed_tendons(spec, changed["joint"], changed["geom"], where)
    kinds = {"joint": spec.joints, "body": spec.bodies, "geom": spec.geoms}
    for kind, mapping in renames.items():
        elements = {e.name: e for e in kinds[kind]}
        for old, new in mapping.items():
            if new != old and new in elements and new not in mapping:
                raise HandError(
                    f"{where}: the model already has a {kind} named {new!r} that the "
                    f"description does not map; mjhand needs that name for {old!r}"
                )
        # Through temporary names, so that a mapping may swap two names.
        moved = {old: new for old, new in mapping.items() if old != new}
        for k, old in enumerate(moved):
            elements[old].name = f"__mjhand_{kind}_{k}"
        for old, new in moved.items():
            elements[old].name = new
    joint, body = renames["joint"], renames["body"]
    geom = renames["geom"]
    for p in spec.pairs:
        p.geomname1 = geom.get(p.geomname1, p.geomname1)
        p.geomname2 = geom.get(p.geomname2, p.geomname2)
    for e in spec.excludes:
        e.bodyname1 = body.get(e.bodyname1, e.bodyname1)
        e.bodyname2 = body.get(e.bodyname2, e.bodyname2)
    for e in spec.equalities:
        mapping = joint if e.type == mujoco.mjtEq.mjEQ_JOINT else body
        e.name1 = mapping.get(e.name1, e.name1)
        e.name2 = mapping.get(e.name2, e.name2)
    by_transmission = {mujoco.mjtTrn.mjTRN_JOINT: joint, mujoco.mjtTrn.mjTRN_BODY: body}
    for a in spec.actuators:
        a.target = by_transmission.get(a.trntype, {}).get(a.target, a.target)
    _restore_tendons(spec, fixed_tendons)
    by_object = {mujoco.mjtObj.mjOBJ_JOINT: joint, mujoco.mjtObj.mjOBJ_BODY: body}
    for s in spec.sensors:
        for attr, kind in (("objname", "objtype"), ("refname", "reftype")):
            names = by_object.get(getattr(s, kind), {})
            setattr(s, attr, names.get(getattr(s, attr), getattr(s, attr)))


def _fixed_tendons(spec: mujoco.MjSpec, joints: dict, geoms: dict, where: str) -> list:
    """Fixed tendons over renamed joints, taken out to be rebuilt (a wrap's target has no
    setter); a spatial tendon over a renamed geom is refused."""
    out = []
    for t in list(spec.tendons):
        wraps = [(w.type, w.target.name if w.target is not None else "", w.coef) for w in t.path]
        if any(kind != mujoco.mjtWrap.mjWRAP_JOINT for kind, _, _ in wraps):
            if any(name in geoms for _, name, _ in wraps):
                raise HandError(f"{where}: tendon {t.name!r} wraps a renamed collision geom")
            continue
        if not any(name in joints for _, name, _ in wraps):
            continue
        attrs = {
            a: getattr(t, a)
            for a in dir(t)
            if not a.startswith("_")
            and a not in ("path", "id", "signature", "info", "default", "compiler")
            and not callable(getattr(t, a))
        }
        out.append((attrs, [(joints.get(n, n), c) for _, n, c in wraps]))
        spec.delete(t)
    return out


def _restore_tendons(spec: mujoco.MjSpec, tendons: list) -> None:
    for attrs, wraps in tendons:
        t = spec.add_tendon()
        for a, v in attrs.items():
            try:
                setattr(t, a, v)
            except (AttributeError, TypeError):
                pass
        for name, coef in wraps:
            t.wrap_joint(name, coef)
