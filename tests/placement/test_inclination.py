"""The MuJoCo inclination scan: angles beside the paper's, clear when kept, collide beyond."""

import dataclasses

import mujoco
import numpy as np
import pytest

from mjhand.model import build_model
from mjhand.paper import PAPER_BASES
from mjhand.placement.inclination import neighbour_distance_mm, scan_inclinations, search_model
from mjhand.placement.text import placement_table
from mjhand.units import rad_from_deg


def test_child_inclinations_beside_the_paper(child):
    print()
    print(placement_table(child))
    found = {f.name: f.inclination_deg for f in child.fingers}
    # Measured (MuJoCo capsules, 0.1 deg steps): the paper's signs, fanning outward, but
    # larger angles than the paper's 7.03 / -5.1 / -7.27 before the flexed fingers touch.
    assert found["middle"] == 0.0
    assert found["index"] > 0 and found["ring"] < 0 and found["little"] < 0
    assert found["index"] == pytest.approx(12.9, abs=0.2)
    assert found["ring"] == pytest.approx(-12.3, abs=0.2)
    assert found["little"] == pytest.approx(-25.1, abs=0.2)
    for name in ("index", "ring"):
        scan = child.finger(name).scan
        assert scan.neighbour == "middle" and scan.clear_from_deg == 0.0
        assert scan.first_collision_deg == pytest.approx(found[name] + scan.sign * 0.1)
        assert scan.collision_flexion_deg == 90.0
    # The ring, fanned out, already overlaps the parallel little finger when extended:
    # the little clears it from about -8 deg and then fans on until the flexed fingers touch.
    little = child.finger("little").scan
    assert little.neighbour == "ring"
    assert -10.0 < little.clear_from_deg < -6.0


def test_inward_fanning_collides_at_once_when_extended(child):
    """Outward is where the room is: turned inward the extended fingers meet within 6 deg."""
    spec = child.spec
    model = search_model(spec)
    assert neighbour_distance_mm(model, spec, "index", "middle", -6.0) < 0.0
    assert neighbour_distance_mm(model, spec, "ring", "middle", 6.0) < 0.0


def test_paper_bases_scanned_by_mujoco(spec):
    """The same scan on the paper's own bases and links, for comparison with its angles."""
    scans = scan_inclinations(spec)
    print()
    for name, scan in scans.items():
        print(
            f"{name}: paper {PAPER_BASES[name][1]:+.2f} deg, MuJoCo scan on the paper's bases "
            f"{scan.inclination_deg:+.1f} deg (clear from {scan.clear_from_deg:+.1f})"
        )
    assert scans["index"].inclination_deg > PAPER_BASES["index"][1] > 0
    assert scans["ring"].inclination_deg < PAPER_BASES["ring"][1] < 0
    assert scans["little"].inclination_deg < 0


def _contacts_while_flexing(model, spec, finger, neighbour, step_deg=0.5):
    """MuJoCo contacts between two fingers while all fingers flex together."""
    data = mujoco.MjData(model)
    bodies = {
        name: {model.body(f"{name}_{link}").id for link in ("proximal", "middle", "distal")}
        for name in (finger, neighbour)
    }
    count = 0
    for q in rad_from_deg(np.arange(0.0, 90.0 + 1e-9, step_deg)):
        for f in spec.fingers:
            for joint in ("mcp", "pip", "dip"):
                data.qpos[model.joint(f"{f.name}_{joint}").qposadr[0]] = q
        mujoco.mj_forward(model, data)
        for contact in data.contact[: data.ncon]:
            b1, b2 = (model.geom_bodyid[g] for g in contact.geom)
            if (b1 in bodies[finger] and b2 in bodies[neighbour]) or (
                b2 in bodies[finger] and b1 in bodies[neighbour]
            ):
                count += 1
    return count


@pytest.mark.parametrize("name", ["index", "ring", "little"])
def test_kept_angle_is_clear_and_one_degree_more_collides(child, name):
    scan = child.finger(name).scan
    kept = child.spec
    model = build_model(kept).compile(scene=True)
    assert _contacts_while_flexing(model, kept, name, scan.neighbour) == 0
    assert neighbour_distance_mm(model, kept, name, scan.neighbour) >= 0.0
    more = kept.finger(name).orientation_deg + scan.sign * 1.0
    further = dataclasses.replace(
        kept,
        fingers=tuple(
            dataclasses.replace(f, orientation_deg=more) if f.name == name else f
            for f in kept.fingers
        ),
    )
    model = build_model(further).compile(scene=True)
    assert _contacts_while_flexing(model, further, name, scan.neighbour) > 0


def test_body_quat_equals_a_rebuilt_model(child):
    """The scan turns fingers on the compiled model; that equals generating the MJCF."""
    spec = child.spec
    flat = dataclasses.replace(
        spec, fingers=tuple(dataclasses.replace(f, orientation_deg=0.0) for f in spec.fingers)
    )
    built = build_model(spec).compile(scene=True)
    for name, neighbour in (("index", "middle"), ("ring", "middle")):
        turned = search_model(flat)
        angle = spec.finger(name).orientation_deg
        got = neighbour_distance_mm(turned, flat, name, neighbour, angle)
        want = neighbour_distance_mm(built, spec, name, neighbour)
        assert got == pytest.approx(want, abs=1e-6)


def test_skipping_certain_steps_keeps_the_small_step_answer(child):
    kwargs = {"flexion_step_deg": 2.0}
    fast = scan_inclinations(child.spec, **kwargs)
    plain = scan_inclinations(child.spec, skip_certain=False, **kwargs)
    for name in fast:
        a, b = fast[name], plain[name]
        assert (a.inclination_deg, a.clear_from_deg, a.first_collision_deg) == (
            b.inclination_deg,
            b.clear_from_deg,
            b.first_collision_deg,
        )
        assert a.evaluations < b.evaluations
