"""The counting gestures mean what they say, read from the simulated hand, not from their
files; and ``gesture check`` exits 1 on an unreachable gesture."""

import mujoco
import numpy as np
import pytest

from mjhand.cli import main
from mjhand.gestures.library import GestureSolver, gesture_dir, load_library
from mjhand.names import FINGERS

# What each count shows, written from the human gestures (with the README's deviations for
# a 7-DoF hand: no hooked index, so 9 bends it; no crossing, so 10 is the fist): each
# finger extended (E), flexed (F) or bent (B), and where the thumb is: "out" (clear of the
# hand), "over" (closed on the curled fingers), "palm" (folded across the palm) or "touch"
# (its pulp on a fingertip pad).
MEANINGS = {
    "count_eu_1": ("FFFF", "out"),
    "count_eu_2": ("EFFF", "out"),
    "count_eu_3": ("EEFF", "out"),
    "count_eu_4": ("EEEF", "out"),
    "count_eu_5": ("EEEE", "out"),
    "count_cn_1": ("EFFF", "over"),
    "count_cn_2": ("EEFF", "over"),
    "count_cn_3": ("BEEE", "touch"),
    "count_cn_4": ("EEEE", "palm"),
    "count_cn_5": ("EEEE", "out"),
    "count_cn_6": ("FFFE", "out"),
    "count_cn_7": ("BBFF", "touch"),
    "count_cn_8": ("EFFF", "out"),
    "count_cn_9": ("BFFF", "over"),
    "count_cn_10": ("FFFF", "over"),
}


@pytest.fixture(scope="module")
def solver(scene_model):
    return GestureSolver(scene_model)


def _collision_geoms(model, prefix: str) -> list[int]:
    return [
        g
        for g in range(model.ngeom)
        if model.geom(g).name.startswith(prefix) and model.geom(g).name.endswith("_collision")
    ]


def _shown(solver: GestureSolver, gesture) -> tuple[str, str]:
    """(finger states, thumb place) of the hand driven from home to the gesture by its
    actuators for 1 s under gravity. Finger: its MCP under 5 deg is E, over 85 deg F, else B.
    Thumb: pulp within 1 mm of a fingertip pad is "touch"; its distal link within 5 mm of
    the palm "palm", within 5 mm of a finger "over"; 10 mm clear of both "out"."""
    m = solver.model
    data = mujoco.MjData(m)
    data.qpos[:] = solver.home
    data.ctrl[:] = solver.actuator_targets(solver.pose(gesture))
    for _ in range(round(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, data)
    states = ""
    for finger in FINGERS:
        angle = np.degrees(data.qpos[m.joint(f"{finger}_mcp").qposadr[0]])
        states += "E" if angle < 5.0 else "F" if angle > 85.0 else "B"
    thumb = _collision_geoms(m, "thumb_distal")

    def gap(others: list[int]) -> float:
        return 1e3 * min(
            mujoco.mj_geomDistance(m, data, a, b, 0.05, None) for a in thumb for b in others
        )

    pulp = data.site("thumb_pulp").xpos
    pad = min(np.linalg.norm(pulp - data.site(f"{f}_tip_target").xpos) for f in FINGERS) * 1e3
    palm = gap(_collision_geoms(m, "palm"))
    fingers = gap([g for f in FINGERS for g in _collision_geoms(m, f)])
    if pad <= 1.0:
        place = "touch"
    elif palm <= 5.0:
        place = "palm"
    elif fingers <= 5.0:
        place = "over"
    elif min(palm, fingers) >= 10.0:
        place = "out"
    else:
        place = f"unclear (palm {palm:.1f} mm, fingers {fingers:.1f} mm, pad {pad:.1f} mm)"
    return states, place


@pytest.mark.parametrize("name", sorted(MEANINGS))
def test_each_count_shows_its_meaning(solver, scene_model, name):
    """Mutations checked (on copies of the files, loaded as a library): count_eu_3 with its
    middle finger ``flexed``, and count_cn_4 with the thumb of count_cn_5 (out instead of
    across the palm), each fail this test."""
    gestures, _ = load_library(scene_model)
    assert _shown(solver, gestures[name]) == MEANINGS[name]


def test_the_counting_library_is_the_one_described():
    names = {p.stem for p in gesture_dir().glob("count_*.toml")}
    assert names == set(MEANINGS)


UNREACHABLE = """
name = "fist_pointing"
description = "A fist that claims its index is out: its check cannot hold."

[fingers]
index = "flexed"
middle = "flexed"
ring = "flexed"
little = "flexed"

[thumb]
cmc_abd = 90.0
cmc_flex = 90.0
mcp = 40.0

[checks]
far_from_palm = ["index_tip"]
near_palm = []
touch = []
"""


def test_gesture_check_exits_1_on_an_unreachable_gesture(tmp_path, capsys):
    """A library with a reachable gesture (count_cn_10, copied) and one whose check fails:
    ``check`` of the reachable one exits 0, ``check --all`` exits 1 and names the failure.

    Mutation checked: ``_gesture_check`` returning ``EXIT_OK`` unconditionally fails it.
    """
    (tmp_path / "count_cn_10.toml").write_text((gesture_dir() / "count_cn_10.toml").read_text())
    (tmp_path / "fist_pointing.toml").write_text(UNREACHABLE)
    base = ["gesture", "--library", str(tmp_path), "check"]
    assert main([*base, "count_cn_10"]) == 0
    capsys.readouterr()
    assert main([*base, "--all"]) == 1
    assert "far_from_palm: index_tip" in capsys.readouterr().out
