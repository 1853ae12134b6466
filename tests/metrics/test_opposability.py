"""Thumb Opposability Index: the formula, the sampling's convergence, the volumes counted
independently."""

import json

import numpy as np
import pytest

from mjhand.cli import main
from mjhand.metrics.cells import swept_cells
from mjhand.metrics.opposability import Opposability, thumb_opposability
from mjhand.model.geometry import hand_geometry
from tests.conftest import run_cli


@pytest.fixture(scope="module")
def default(spec):
    return thumb_opposability(hand_geometry(spec))


def test_formula(default):
    total = sum(v for f in default.volumes_mm3.values() for v in f.values())
    assert default.toi == pytest.approx(total / default.thumb_length_mm**3)
    assert default.thumb_length_mm == pytest.approx(30.8 + 22.6 + 20.7)
    per_finger = np.array(list(default.per_finger_mm3.values()))
    assert default.rsd_percent == pytest.approx(per_finger.std() / per_finger.mean() * 100)
    # Every finger's tip shares volume with the thumb tip: the thumb opposes all four.
    assert all(default.volumes_mm3[f]["tip"] > 0 for f in default.volumes_mm3)


def test_weights(spec, default):
    geometry = hand_geometry(spec)
    zero = {f: {p: 0.0 for p in ("mcp", "pip", "dip", "tip")} for f in default.volumes_mm3}
    assert thumb_opposability(geometry, weights=zero).toi == 0.0
    double = {f: {p: 2.0 for p in ("mcp", "pip", "dip", "tip")} for f in default.volumes_mm3}
    assert thumb_opposability(geometry, weights=double).toi == pytest.approx(2 * default.toi)


def test_doubling_the_sampling_changes_toi_by_less_than_2_percent(spec, default):
    finer = thumb_opposability(
        hand_geometry(spec),
        thumb_samples=2 * default.thumb_samples,
        finger_samples=2 * default.finger_samples - 1,
    )
    assert abs(finer.toi - default.toi) / default.toi < 0.02, (default.toi, finer.toi)


def test_a_thumb_far_from_the_fingers_opposes_nothing(spec):
    far = thumb_opposability(hand_geometry(spec.with_thumb_base(-200, 0, 0, 45)))
    assert far.toi == 0.0


def test_cli_json_is_deterministic(capsys):
    outputs = []
    for _ in range(2):
        assert main(["toi", "--json"]) == 0
        outputs.append(capsys.readouterr().out)
    assert outputs[0] == outputs[1]
    result = json.loads(outputs[0])
    assert set(result) >= {
        "toi",
        "rsd_percent",
        "thumb_length_mm",
        "cell_mm",
        "volumes_mm3",
        "per_finger_mm3",
    }


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (
            ["toi", "--cell", "0"],
            "--cell: 0: out of range; accepted: a number >= 0.25 and <= 10 mm",
        ),
        (["toi", "--thumb-base", "1", "2"], "expected 4 arguments"),
    ],
)
def test_bad_input(capsys, argv, expected):
    status, err = run_cli(argv, capsys)
    assert status == 2 and expected in err and err.count("\n") == 1


def _far_cap(model, data, geom: str, body: str) -> np.ndarray:
    """World centre of a capsule's end cap farther from its body's origin (MuJoCo's)."""
    g = model.geom(geom).id
    axis = data.geom_xmat[g].reshape(3, 3)[:, 2]
    ends = [data.geom_xpos[g] + s * model.geom_size[g, 1] * axis for s in (-1.0, 1.0)]
    return max(ends, key=lambda e: np.linalg.norm(e - data.xpos[model.body(body).id]))


def _swept_cells_by_brute_force(centres_m: np.ndarray, radius_m: float, cell_m: float) -> set:
    """The grid cells within ``radius`` (in cells, centre to centre) of a cell holding a ball
    centre: the TOI's definition, by a KD-tree over every cell of the bounding box."""
    from scipy.spatial import cKDTree

    marked = np.unique(np.floor(centres_m / cell_m).astype(np.int64), axis=0)
    pad = int(np.ceil(radius_m / cell_m)) + 1
    lows, highs = marked.min(0), marked.max(0)
    axes = [np.arange(lo - pad, hi + pad + 1) for lo, hi in zip(lows, highs, strict=True)]
    cells = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    distance, _ = cKDTree(marked).query(cells, distance_upper_bound=radius_m / cell_m + 1e-9)
    return {tuple(c) for c in cells[np.isfinite(distance)]}


def test_one_shared_volume_computed_independently(spec, hand):
    """v_ij of the index tip, recomputed from MuJoCo alone: the thumb's distal end-cap
    centres over a 24^3 joint grid and the index's over 181 flexions (``mj_kinematics`` on
    the compiled model, in the palm's frame), swept into 2 mm cells by a KD-tree, counted
    and times the cell's 8 mm^3. It must equal ``Opposability``'s within 1 % (a cell or two
    can fall either side of a floor). Measured: 3456 mm^3 both ways (432 cells).

    (The grid definition itself sits above the continuous volume: points on a 0.5 mm
    lattice give 2626 mm^3 for this pair at 48 samples, against 3608 at 2 mm cells and 3186
    at 1 mm; that bias is the definition's, stated in the README by the 1 mm figure.)

    Mutations checked: the cell volume ``cell_mm**2`` and the thumb centres left in metres
    (``self._thumb_centres_mm = centres``) in ``Opposability`` both fail this test.
    """
    import itertools

    import mujoco

    model = hand.compile(scene=False)
    data = mujoco.MjData(model)
    palm = model.body("palm").id

    def adr(joint: str) -> int:
        return int(model.jnt_qposadr[model.joint(joint).id])

    def in_palm(point: np.ndarray) -> np.ndarray:
        return data.xmat[palm].reshape(3, 3).T @ (point - data.xpos[palm])

    samples = 24
    grids = [
        np.linspace(*model.jnt_range[model.joint(f"thumb_{j}").id], samples)
        for j in ("cmc_abd", "cmc_flex", "mcp")
    ]
    thumb = []
    for abd, flex, mcp in itertools.product(*grids):
        data.qpos[:] = 0.0
        data.qpos[[adr("thumb_cmc_abd"), adr("thumb_cmc_flex"), adr("thumb_mcp")]] = abd, flex, mcp
        data.qpos[adr("thumb_ip")] = spec.thumb.coupling_ip * mcp
        mujoco.mj_kinematics(model, data)
        thumb.append(in_palm(_far_cap(model, data, "thumb_distal_collision", "thumb_distal")))
    index = []
    for q in np.linspace(0.0, np.radians(90.0), 181):
        data.qpos[:] = 0.0
        data.qpos[[adr("index_mcp"), adr("index_pip"), adr("index_dip")]] = q
        mujoco.mj_kinematics(model, data)
        index.append(in_palm(_far_cap(model, data, "index_distal_collision", "index_distal")))
    cell = 2e-3
    radius = {
        g: model.geom_size[model.geom(f"{g}_distal_collision").id, 0] for g in ("thumb", "index")
    }
    shared = _swept_cells_by_brute_force(np.array(thumb), radius["thumb"], cell)
    shared &= _swept_cells_by_brute_force(np.array(index), radius["index"], cell)
    brute = len(shared) * 8.0  # mm^3
    library = Opposability(hand_geometry(spec), thumb_samples=samples)
    measured = library.measure(*spec.thumb.base_mm, spec.thumb.theta_z_deg)
    assert brute > 1000.0
    assert measured.volumes_mm3["index"]["tip"] == pytest.approx(brute, rel=0.01)


def test_bases_measured_together_equal_each_counted_by_sets(spec):
    """``measure_many`` (one swept grid for the bases sharing theta and the cell fraction,
    a linear-index lookup) gives for every base the counts of a plain set intersection of
    the thumb's swept cells, moved by the base, with each finger position's cells.

    Mutation checked: the linear index built with the strides of the swept grid instead of
    the box laid over it fails this test.
    """
    from mjhand.model.geometry import rot_z

    measure = Opposability(hand_geometry(spec), thumb_samples=12, finger_samples=46)
    bases = np.array(
        [[12, 2, -5, 45], [13, 2, -5, 45], [15, -1, -12, 55], [0, 14, 0, 30], [200, 0, 0, 45]],
        dtype=float,
    )
    together = measure.measure_many(bases)
    cell = measure.cell_mm
    for base, result in zip(bases, together, strict=True):
        centres = measure._thumb_centres_mm @ rot_z(np.radians(base[3])).T + base[:3]
        thumb = {
            tuple(c)
            for c in swept_cells(centres / 1e3, measure._radius_cells * cell / 1e3, cell / 1e3)
        }
        for finger, positions in measure._finger_cells.items():
            for position, cells in positions.items():
                shared = len(thumb & {tuple(c) for c in cells})
                assert result.volumes_mm3[finger][position] == shared * cell**3, (base, finger)
    assert together[-1].toi == 0.0 and together[0].toi > 0.1
