"""The thumb-base search: the fast path gives the exact path's answer, the screen is sound."""

import csv
import json

import numpy as np
import pytest

from mjhand.cli import main
from mjhand.metrics.opposability import Opposability
from mjhand.metrics.targets import target_positions
from mjhand.model.geometry import hand_geometry
from mjhand.model.kinematics import expand_actuated, site_positions
from mjhand.names import TARGETS
from mjhand.search.grid import default_space, parse_space, run_search, write_search

from conftest import PADS, SMALL_SPACE, run_cli


@pytest.fixture(scope="module")
def small():
    return parse_space(SMALL_SPACE)


@pytest.fixture(scope="module")
def fast(pads_search):
    return pads_search


@pytest.fixture(scope="module")
def exact(spec, small):
    """The reference: every base through the whole test, on 2 worker processes."""
    from mjhand.runner import Runner

    with Runner(2) as runner:
        return run_search(spec, small, exact=True, runner=runner, **PADS)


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


def _closest_approach(spec, geometry, base, rng, samples=2000, rounds=8, tries=32):
    """Per target, the smallest pulp-to-target distance [mm] forward kinematics finds at
    ``base``: the best of ``samples`` random configurations, then ``rounds`` of random local
    search around each target's best (steps shrinking from an eighth of each range)."""
    moved = hand_geometry(spec.with_thumb_base(*base))
    lo = np.array([a.range[0] for a in geometry.actuators])
    hi = np.array([a.range[1] for a in geometry.actuators])

    def distances(u, names):
        q = expand_actuated(geometry, u)
        pulp = site_positions(moved, q, sites=("thumb_pulp",))["thumb_pulp"]
        targets = target_positions(moved, q, names)
        return np.stack([np.linalg.norm(pulp - targets[t], axis=1) for t in names], 1) * 1e3

    u = rng.uniform(lo, hi, size=(samples, len(lo)))
    d = distances(u, TARGETS)
    out = d.min(axis=0)
    for j, name in enumerate(TARGETS):
        best_u, step = u[d[:, j].argmin()], (hi - lo) / 8
        for _ in range(rounds):
            trial = np.clip(best_u + rng.normal(size=(tries, len(lo))) * step, lo, hi)
            near = distances(trial, (name,))[:, 0]
            if near.min() < out[j]:
                out[j], best_u = near.min(), trial[near.argmin()]
            step = step * 0.7
    return out


def test_the_screen_bound_is_below_every_real_distance(spec, reach_screen):
    """For random bases, the closest pulp-to-target approach forward kinematics finds (random
    joint values refined by a local search) is never below the screen's lower bound, and the
    bound is tight: the measured gap is 2.9 mm at the least and 4.4 mm at the median (the
    screen's slack, 2.6 to 3.5 mm plus the voxel diagonal, is most of it; the old check's
    400 random configurations left a median gap near 15 mm).

    Mutations checked: ``ReachScreen.bounds`` returning the bound 3 mm higher (slack less 3
    mm) fails the first assertion; 3.5 mm lower (slack doubled) fails the second.
    """
    geometry = hand_geometry(spec)
    screen = reach_screen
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
    closest = np.array([_closest_approach(spec, geometry, base, rng) for base in bases])
    gap = closest - bounds
    assert gap.min() >= -1e-6, np.unravel_index(gap.argmin(), gap.shape)
    # ... and it is not vacuous: within a few mm of the closest approach found.
    assert np.median(gap) < 5.0, np.median(gap)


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


def test_a_spent_budget_leaves_unverified_rows_and_an_incomplete_result(
    spec, small, reach_screen, monkeypatch, tmp_path
):
    """With a budget of one Kapandji test, the bases that could still change the answer are
    ``unverified``, the result and best.json say ``complete: false`` and the table says so.
    The bases with no home pose verified on the way (ten here, at x = 16 mm) fail with that
    note and spend nothing: exactly one verification ran targets.

    Mutations checked: ``run_search`` ignoring the budget (``budget is not None and False``)
    and counting every verification against it (``spent += 1``) both fail this test.
    """
    import mjhand.search.grid as search

    monkeypatch.setattr(search.ReachScreen, "of", classmethod(lambda cls, *a, **k: reach_screen))
    result = run_search(spec, small, budget=1, **PADS)
    counts = result.counts()
    verified = [r for r in result.rows if r.status in ("pass", "fail")]
    assert sum(r.checked > 0 for r in verified) == 1
    homeless = [r for r in verified if r.note == "no home pose"]
    assert len(homeless) == 10 and all(r.status == "fail" and r.checked == 0 for r in homeless)
    assert counts["unverified"] > 0 and not result.complete
    write_search(result, tmp_path)
    best = json.loads((tmp_path / "best.json").read_text())
    assert best["complete"] is False and best["statuses"]["unverified"] == counts["unverified"]
    assert "incomplete: the budget of verifications ran out" in search.top_table(result)


def test_a_base_with_no_home_pose_fails_with_the_note(spec):
    """The README's base (20, 8, -12) mm, 40 deg: the thumb's metacarpal blocks the fist, the
    model has no home pose, and the verification fails it with the note ``no home pose``
    without running a target (so it spends no budget).

    Mutation checked: ``verify_task`` catching ``RuntimeError`` instead of ``ModelError`` lets
    the error through and fails this test.
    """
    from mjhand.search.grid import Row, VerifyTask, verify_task

    check = VerifyTask(0, spec, (20.0, 8.0, -12.0, 40.0), 1.0, 0.5, 0, TARGETS, None)
    k, verification = verify_task(check)
    assert k == 0 and verification == {
        "checked": 0,
        "reached": 0,
        "passed": False,
        "note": "no home pose",
    }
    row = Row(20.0, 8.0, -12.0, 40.0)
    row.record(verification)
    assert (row.status, row.note) == ("fail", "no home pose")
