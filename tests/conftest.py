"""Shared fixtures. The GL back end and one BLAS thread are chosen before mujoco and numpy
are first imported, as ``import mjhand`` does for the command line."""

import os
import sqlite3

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

from pathlib import Path

import mujoco
import numpy as np
import pytest

from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.model import HandModel, build_model
from mjhand.spec import HandSpec, default_spec

REPO = Path(__file__).resolve().parents[1]

# A small thumb-base search space: from far behind the palm (out of reach: the screen
# rejects those bases) to the thumb side.
SMALL_SPACE = """
x_mm = { min = -40.0, max = 16.0, step = 14.0 }
y_mm = { min = -2.0, max = 6.0, step = 4.0 }
z_mm = { min = -8.0, max = -2.0, step = 3.0 }
theta_deg = { min = 45.0, max = 60.0, step = 15.0 }
"""
# The fingertip pads at 2 mm: a cheap test many of these bases pass, so that searches have
# a ranking to compare in seconds (a full 16-target verification costs several seconds).
PADS = {"targets": ("index_tip", "middle_tip"), "settings": KapandjiSettings(2.0, 2.0)}


@pytest.fixture(scope="session")
def spec() -> HandSpec:
    return default_spec()


@pytest.fixture(scope="session")
def crowded_spec(spec: HandSpec) -> HandSpec:
    """The default hand with the index's base moved onto the middle's: their proximal
    capsules overlap by 0.834 mm with the fingers extended, so there is no home pose."""
    import dataclasses

    return dataclasses.replace(
        spec,
        fingers=tuple(
            dataclasses.replace(f, base_mm=(59.3, 14.0, -1.8)) if f.name == "index" else f
            for f in spec.fingers
        ),
    )


@pytest.fixture(scope="session")
def hand(spec: HandSpec) -> HandModel:
    return build_model(spec)


@pytest.fixture(scope="session")
def scene_model(hand: HandModel) -> mujoco.MjModel:
    return hand.compile(scene=True)


@pytest.fixture()
def home_data(scene_model: mujoco.MjModel) -> mujoco.MjData:
    data = mujoco.MjData(scene_model)
    mujoco.mj_resetDataKeyframe(scene_model, data, scene_model.key("home").id)
    mujoco.mj_forward(scene_model, data)
    return data


def run_cli(argv: list[str], capsys) -> tuple[int, str]:
    """Run the mjhand CLI in-process: (exit status, stderr), argparse exits included."""
    from mjhand.cli import main

    try:
        status = main(argv)
    except SystemExit as exit_:
        status = exit_.code
    return status, capsys.readouterr().err


SEARCH_OUTPUTS = ("candidates.csv", "best.json")


def same_search_outputs(a: Path, b: Path) -> bool:
    """Whether two search folders hold byte-identical candidates.csv and best.json."""
    import filecmp

    return all(filecmp.cmp(a / f, b / f, shallow=False) for f in SEARCH_OUTPUTS)


@pytest.fixture(scope="session")
def space_file(tmp_path_factory) -> Path:
    """SMALL_SPACE as a file, for the CLI."""
    path = tmp_path_factory.mktemp("space") / "small.toml"
    path.write_text(SMALL_SPACE)
    return path


@pytest.fixture(scope="session")
def pads_search_dir(pads_search, tmp_path_factory) -> Path:
    """The outputs of the uninterrupted pads search (one worker, in this process)."""
    from mjhand.search import write_search

    out = tmp_path_factory.mktemp("pads_search")
    write_search(pads_search, out)
    return out


@pytest.fixture(scope="session")
def pads_search(spec: HandSpec):
    """The fast search of the small space on the pads test, one worker, no journal."""
    from mjhand.search import parse_space, run_search

    return run_search(spec, parse_space(SMALL_SPACE), **PADS)


@pytest.fixture(scope="session")
def default_kapandji(spec, scene_model):
    """The 16-target Kapandji test of the default hand at the paper's base, seed 0 (about
    7 s): shared by test_kapandji and the README's figures."""
    from mjhand.metrics.kapandji import run_kapandji

    return run_kapandji(scene_model, thumb_base=spec.thumb.base)


@pytest.fixture(scope="session")
def reach_screen(spec):
    """The thumb-base search's reach screen of the default hand (several seconds to build)."""
    from mjhand.model.geometry import hand_geometry
    from mjhand.search import ReachScreen

    return ReachScreen.of(hand_geometry(spec))


def image_drift(a, b) -> tuple[float, float]:
    """(mean absolute difference [0-255], share of pixels [%] with a channel more than 40
    apart) between two images of one shape."""
    import numpy as np

    a, b = np.asarray(a, dtype=int), np.asarray(b, dtype=int)
    assert a.shape == b.shape, (a.shape, b.shape)
    diff = np.abs(a - b)
    return float(diff.mean()), float((diff.max(axis=2) > 40).mean() * 100.0)


# A committed render is redrawn pixel for pixel here (measured drift 0, 0). A pose moved by
# 2 deg at one joint drifts far more: hand.png 0.14 mean / 0.09 % of pixels (thumb_cmc_abd,
# the smallest found) to 0.66 / 0.56 % (index_mcp); the index-tip Kapandji render 0.17 / 0.06 %
# at 1 deg of thumb_cmc_abd. The old limit (mean < 1) passed all of those.
DRIFT_MEAN = 0.05
DRIFT_PIXELS_PERCENT = 0.02


def assert_no_drift(committed, fresh, what: str) -> None:
    mean, pixels = image_drift(committed, fresh)
    assert mean < DRIFT_MEAN and pixels < DRIFT_PIXELS_PERCENT, (what, mean, pixels)


def assert_jacobian_matches_finite_differences(model, task, q, atol: float = 1e-7) -> None:
    """A mink task's Jacobian at ``q`` against central differences of its error, each taken
    along one tangent direction with ``mj_integratePos``."""
    import mink
    import numpy as np

    jacobian = task.compute_jacobian(mink.Configuration(model, q))
    h = 1e-6
    for k in range(model.nv):
        dv = np.zeros(model.nv)
        dv[k] = h
        plus, minus = q.copy(), q.copy()
        mujoco.mj_integratePos(model, plus, dv, 1.0)
        mujoco.mj_integratePos(model, minus, -dv, 1.0)
        fd = (
            task.compute_error(mink.Configuration(model, plus))
            - task.compute_error(mink.Configuration(model, minus))
        ) / (2 * h)
        np.testing.assert_allclose(jacobian[:, k], fd, atol=atol)


# -- shared by the fault tests (test_faults, test_lock, test_lifecycle, search/test_journal) --

PADS_ARGS = ["--target", "index_tip", "--target", "middle_tip", "--tol", "2", "--eps", "2"]
ENV = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}


def tree(root: Path) -> set[str]:
    """Every path below ``root``, relative to it."""
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def one_line(err: str) -> None:
    """Assert that ``err`` is a single line, with no traceback."""
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert "Traceback" not in err, err


def fake_journal(folder: Path, kind: str) -> bytes:
    """A ``journal.sqlite`` in a new ``folder`` that mjhand must refuse: ``corrupt`` (an SQLite
    header, then noise) or ``foreign`` (another program's database); its bytes."""
    folder.mkdir()
    path = folder / "journal.sqlite"
    if kind == "corrupt":
        path.write_bytes(b"SQLite format 3\x00" + bytes(range(256)) * 16)
    elif kind == "foreign":
        with sqlite3.connect(path) as db:
            db.execute("CREATE TABLE photos (id INTEGER PRIMARY KEY, name TEXT)")
            db.execute("INSERT INTO photos VALUES (1, 'holiday.jpg')")
        sqlite3.connect(path).close()
    return path.read_bytes()


# -- finger placement, shared by tests/placement/ ----------------------------------------


@pytest.fixture(scope="session")
def child():
    """The fingers placed for the child hand's size (127.5 x 63.2 mm): ``Placement``."""
    from mjhand.placement import place_fingers

    return place_fingers(127.5, 63.2)


@pytest.fixture(scope="session")
def adult():
    """The fingers placed for an adult hand's size (180 x 80 mm): ``Placement``."""
    from mjhand.placement import place_fingers

    return place_fingers(180.0, 80.0)


@pytest.fixture(scope="session")
def adroit():
    """The Shadow hand of Adroit through its shipped description (the ``robots`` extra:
    gymnasium-robotics); skipped, with the reason, without it."""
    pytest.importorskip(
        "gymnasium_robotics", reason="Adroit needs the robots extra: pip install '.[robots]'"
    )
    from mjhand.hand.preparation import prepared

    return prepared("adroit")


@pytest.fixture(scope="session")
def adroit_kapandji(adroit):
    """The 16-target Kapandji test on Adroit (about 5 s), with the clinical positions."""
    from mjhand.metrics.kapandji import run_kapandji

    return run_kapandji(adroit.model)


def assert_replays(hand, row: dict, tol_mm: float, eps_mm: float, pairs) -> np.ndarray:
    """One described hand's Kapandji answer (a JSON row) replayed in a fresh MjData with
    ``mj_forward``: the pulp-to-target distance and the deepest of ``pairs`` are the
    reported ones, every joint inside its range, the held joints where the description
    holds them, and the verdict follows those figures. Returns the replayed qpos."""
    from mjhand.metrics.kapandji_results import replay

    model = hand.model
    q, error, deepest = replay(model, hand.home(), row, pairs)
    assert error == pytest.approx(row["error_mm"], abs=0.01)
    assert deepest == pytest.approx(row["min_distance_mm"], abs=0.01)
    lo, hi = model.jnt_range.T
    rounding = np.radians(1e-4)  # the JSON's degrees have 4 decimals
    inside = (q[model.jnt_qposadr] >= lo - rounding) & (q[model.jnt_qposadr] <= hi + rounding)
    assert inside.all()
    for joint, value in hand.description.fixed.items():
        assert np.degrees(q[model.joint(joint).qposadr[0]]) == pytest.approx(value)
    assert row["reached"] == (error <= tol_mm and deepest >= -eps_mm)
    return q
