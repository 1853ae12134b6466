"""The grid search: the fast path gives the exact path's answer, its shortcuts skip work,
and a spent budget says the result is incomplete."""

import json

import numpy as np
import pytest

from mjhand.cli import main
from mjhand.metrics.opposability import Opposability
from mjhand.model.geometry import hand_geometry
from mjhand.search import parse_space, run_search, top_table, write_search
from tests.conftest import PADS, SMALL_SPACE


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


def test_cli_far_bases_are_rejected_and_none_found(tmp_path, capsys):
    space = tmp_path / "far.toml"
    space.write_text(SMALL_SPACE.replace("max = 16.0, step = 14.0", "max = -30.0, step = 10.0"))
    status = main(["search", "--space", str(space), "--out", str(tmp_path / "out")])
    assert status == 1
    assert "no base passes" in capsys.readouterr().out
    best = json.loads((tmp_path / "out" / "best.json").read_text())
    assert best["best"] is None and best["statuses"]["rejected"] == best["candidates"] == 36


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
    import mjhand.search.grid as grid

    monkeypatch.setattr(grid.ReachScreen, "of", classmethod(lambda cls, *a, **k: reach_screen))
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
    assert "incomplete: the budget of 1 Kapandji tests is spent" in top_table(result)


def test_a_search_whose_bases_all_fail_stops_early_and_says_why(
    spec, small, reach_screen, monkeypatch, tmp_path
):
    """Every verified base fails (a stand-in for the Kapandji test: the middle tip, the thumb
    distal against the palm): with a patience of 3 the search stops after 3 tests, leaves
    the rest ``unverified``, and its result, best.json and table say why: the target, how
    often, how close, against what, and what to change. The failing target is tried first
    on the bases after the first (learnt), so a failing base costs one target.

    Mutations checked: ignoring ``patience`` (``patience is not None and False``), and
    ``hardest_first`` ignoring the failures seen, both fail this test.
    """
    import mjhand.search.grid as grid

    orders = []

    def fails(task):
        orders.append(task.order)
        miss = {"target": "middle_tip", "error_mm": 4.25, "closest_pair": ["palm", "thumb_distal"]}
        return task.k, {"checked": 1, "reached": 0, "passed": False, "failed": miss}

    monkeypatch.setattr(grid.ReachScreen, "of", classmethod(lambda cls, *a, **k: reach_screen))
    monkeypatch.setattr(grid, "verify_task", fails)
    result = run_search(spec, small, patience=3, budget=60, **PADS)
    assert len(orders) == 3
    assert all(order[0] == "middle_tip" for order in orders[1:])
    assert result.best is None and result.counts()["unverified"] > 0
    assert result.stopped == "3 Kapandji tests in a row failed, none passed (patience 3)"
    assert result.failures == [
        {
            "target": "middle_tip",
            "bases": 3,
            "min_error_mm": 4.25,
            "closest_pairs": [{"pair": ["palm", "thumb_distal"], "bases": 3}],
        }
    ]
    advice = " ".join(result.advice())
    assert "--space" in advice and "--budget" in advice and "palm against thumb_distal" in advice
    write_search(result, tmp_path)
    best = json.loads((tmp_path / "best.json").read_text())
    assert best["stopped"] == result.stopped and best["failing_targets"] == result.failures
    table = top_table(result)
    assert "middle_tip failed first on 3 bases, closest 4.25 mm" in table
    assert "to change:" in table
