"""The thumb-base search: the fast path gives the exact path's answer, the screen is sound."""

import csv
import json

import numpy as np
import pytest

from mjhand.cli import main
from mjhand.geometry import hand_geometry
from mjhand.kinematics import sample_configurations, site_positions
from mjhand.opposability import Opposability
from mjhand.search import (
    TARGETS,
    ReachScreen,
    default_space,
    parse_space,
    run_search,
    write_search,
)
from mjhand.targets import target_positions

from conftest import PADS, SMALL_SPACE, run_cli


@pytest.fixture(scope="module")
def small():
    return parse_space(SMALL_SPACE)


@pytest.fixture(scope="module")
def fast(pads_search):
    return pads_search


@pytest.fixture(scope="module")
def exact(spec, small):
    return run_search(spec, small, exact=True, **PADS)


def test_the_default_space_has_the_issues_40131_bases(spec):
    space = default_space(spec)
    assert space.size == len(space.candidates()) == 40131
    assert space.rsd_threshold_percent == 20.0


def test_fast_and_exact_give_the_same_answer(fast, exact):
    assert exact.best is not None
    assert fast.best.base == exact.best.base
    assert fast.best.toi == exact.best.toi
    assert fast.best.rsd_percent == exact.best.rsd_percent
    assert [r.base for r in fast.ranking] == [r.base for r in exact.ranking]
    assert len(exact.ranking) == 10


def test_the_screen_never_rejects_a_base_the_exact_path_passes(fast, exact):
    passed = {r.base for r in exact.rows if r.passed}
    rejected = {r.base for r in fast.rows if r.status == "rejected"}
    assert passed and rejected and not passed & rejected
    # Each verified verdict of the fast path is the exact path's.
    verdict = {r.base: r.passed for r in exact.rows}
    assert all(verdict[r.base] == r.passed for r in fast.rows if r.status in ("pass", "fail"))


def test_the_shortcuts_skip_work(fast, exact):
    counts = fast.counts()
    assert counts["rejected"] > 0 and counts["not_needed"] > 0
    assert sum(r.checked for r in fast.rows) < sum(r.checked for r in exact.rows) / 2
    assert set(exact.counts()) == set(counts)
    assert exact.counts()["rejected"] == exact.counts()["not_needed"] == 0


def test_the_screen_bound_is_below_every_real_distance(spec):
    """For random bases and random joint values, the pulp-to-target distance (forward
    kinematics) is never below the screen's lower bound."""
    geometry = hand_geometry(spec)
    screen = ReachScreen.of(geometry)
    rng = np.random.default_rng(7)
    bases = np.column_stack(
        [
            rng.uniform(-10, 30, 12),
            rng.uniform(-10, 20, 12),
            rng.uniform(-15, 5, 12),
            rng.uniform(0, 90, 12),
        ]
    )
    bounds = screen.bounds(bases)
    q = sample_configurations(geometry, 400, rng)
    closest = np.full_like(bounds, np.inf)
    for b, base in enumerate(bases):
        moved = hand_geometry(spec.with_thumb_base(*base))
        pulp = site_positions(moved, q, sites=("thumb_pulp",))["thumb_pulp"]
        targets = target_positions(moved, q, TARGETS)
        for j, t in enumerate(TARGETS):
            gap = np.linalg.norm(pulp - targets[t], axis=1) * 1e3
            closest[b, j] = gap.min()
    assert np.all(closest >= bounds - 1e-6)
    # ... and it is not vacuous: within a few mm of the sampled closest approach.
    assert np.median(closest - bounds) < 15.0


def test_the_top_five_is_stable_under_finer_cells_and_sampling(spec, fast):
    """Doubled sampling swaps at most one pair of the top five. 1 mm cells may reorder more
    (measured: 2 swaps here), but only bases whose 2 mm TOIs are within 1 % of each other:
    closer than the grid can tell apart."""
    geometry = hand_geometry(spec)
    top = fast.ranking[:5]

    def swapped(measure) -> list[tuple[int, int]]:
        tois = np.array([measure.measure(*r.base).toi for r in top])
        return [(i, j) for i in range(5) for j in range(i + 1, 5) if tois[i] < tois[j]]

    assert len(swapped(Opposability(geometry, thumb_samples=96, finger_samples=361))) <= 1
    for i, j in swapped(Opposability(geometry, cell_mm=1.0)):
        assert (top[i].toi - top[j].toi) / top[i].toi < 0.01, (i, j)


def test_outputs(tmp_path, fast):
    paths = write_search(fast, tmp_path)
    assert {p.name for p in paths} == {
        "candidates.csv",
        "best.json",
        "toi_xy.png",
        "status.png",
        "rsd_vs_toi.png",
    }
    with (tmp_path / "candidates.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(fast.rows)
    assert list(rows[0])[:10] == [
        "x_mm",
        "y_mm",
        "z_mm",
        "theta_deg",
        "status",
        "reached",
        "passed",
        "toi",
        "rsd_percent",
        "kept",
    ]
    best = json.loads((tmp_path / "best.json").read_text())
    assert best["best"]["x_mm"] == fast.best.x_mm
    assert best["statuses"] == fast.counts()
    assert not list(tmp_path.glob(".*"))


def test_cli_far_bases_are_rejected_and_none_found(tmp_path, capsys):
    space = tmp_path / "far.toml"
    space.write_text(SMALL_SPACE.replace("max = 16.0, step = 14.0", "max = -30.0, step = 10.0"))
    status = main(["search", "--space", str(space), "--out", str(tmp_path / "out")])
    assert status == 1
    assert "no base passes" in capsys.readouterr().out
    best = json.loads((tmp_path / "out" / "best.json").read_text())
    assert best["best"] is None and best["statuses"]["rejected"] == best["candidates"] == 36


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (SMALL_SPACE.replace("step = 14.0", "step = 0.0"), "x_mm.step = 0.0: out of range"),
        (SMALL_SPACE.replace("step = 14.0", "step = -1.0"), "x_mm.step = -1.0: out of range"),
        (SMALL_SPACE.replace("min = -40.0", "min = 40.0"), "x_mm = "),
        (SMALL_SPACE + "w_mm = 3\n", "w_mm: unknown key"),
        (SMALL_SPACE.replace("min = -2.0", "min = 'a'"), "y_mm.min = 'a': expected a number"),
        ("x_mm = 1", "missing"),
    ],
)
def test_bad_spaces_exit_2_with_one_line(tmp_path, capsys, text, message):
    space = tmp_path / "bad.toml"
    space.write_text(text)
    status, err = run_cli(["search", "--space", str(space), "--out", str(tmp_path)], capsys)
    assert status == 2
    assert err.count("\n") == 1 and message in err, err
    assert not (tmp_path / "candidates.csv").exists()


def test_the_progress_bar_draws_on_a_terminal_only():
    import io

    from mjhand.progress import Progress

    class Tty(io.StringIO):
        def isatty(self):
            return True

    for stream, drawn in ((Tty(), True), (io.StringIO(), False)):
        with Progress("search", 4, stream) as bar:
            for _ in range(4):
                bar.advance()
        text = stream.getvalue()
        assert ("4/4" in text and "ETA" in text) == drawn
