"""The thumb-axis search: the Pareto filter on explicit scores, the candidates it draws, and
a search that must recover a known answer (the real test on 3 candidates, a planted best
set through the whole pipeline), resumed from its journal."""

import math

import numpy as np
import pytest

import mjhand.search.axes as axes_module
from mjhand.cli import main
from mjhand.errors import MjhandError
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.runner import Runner
from mjhand.search.axes import run_axes
from mjhand.search.axes_files import write_axes
from mjhand.search.axis_space import AxisCandidate, AxisSpace, angles_of, axis_of, spec_candidate
from mjhand.search.pareto import dominates, dominators, pareto_front
from mjhand.spec import default_spec


def test_the_front_keeps_exactly_the_non_dominated():
    scores = [
        (16, 0, 0.20),  # 0: best 16-target count, but dominates 2 only
        (9, 8, 0.15),  # 1: the best clinical score
        (16, 0, 0.10),  # 2: dominated by 0 (worse TOI only)
        (12, 0, 0.25),  # 3: the best TOI
        (9, 8, 0.15),  # 4: equal to 1: neither dominates the other
        (9, 7, 0.15),  # 5: dominated by 1 and 4 (one objective worse)
        (8, 8, 0.14),  # 6: dominated by 1 (two worse)
    ]
    assert pareto_front(scores) == [0, 1, 3, 4]
    assert dominators(scores, 5) == [1, 4]
    assert dominators(scores, 2) == [0]
    assert dominators(scores, 0) == []
    assert not dominates(scores[1], scores[4])
    assert pareto_front([]) == []
    with pytest.raises(ValueError):
        pareto_front([(1, 2, float("nan"))])


def test_angles_and_axes_are_inverse():
    rng = np.random.default_rng(1)
    for _ in range(50):
        v = rng.normal(size=3)
        v /= np.linalg.norm(v)
        np.testing.assert_allclose(axis_of(*angles_of(tuple(v))), v, atol=1e-12)
    np.testing.assert_allclose(axis_of(90.0, 0.0), (0, 1, 0), atol=1e-12)
    np.testing.assert_allclose(axis_of(0.0, 90.0), (0, 0, 1), atol=1e-12)


def test_candidates_are_seeded_inside_the_space_and_the_spec_s_own_first():
    spec = default_spec()
    space = AxisSpace(20.0, (40.0, 80.0))
    drawn = space.candidates(spec, 30, seed=3)
    assert drawn == space.candidates(spec, 30, seed=3)
    assert drawn[:10] == space.candidates(spec, 10, seed=3)  # a larger N extends
    assert drawn[1:] != space.candidates(spec, 30, seed=4)[1:]
    own = spec_candidate(spec)
    assert drawn[0] == own
    np.testing.assert_allclose(own.axes().cmc_flex, spec.thumb.axis.cmc_flex, atol=1e-12)
    for c in drawn[1:]:
        assert 40.0 <= c.pulp_deg <= 80.0
        for name in ("cmc_abd", "cmc_flex", "mcp"):
            (az, el), (az0, el0) = getattr(c, name), getattr(own, name)
            assert abs((az - az0 + 180) % 360 - 180) <= 20.0 + 1e-9
            assert abs(el - el0) <= 20.0 + 1e-9
        for axis in c.axes()[1:]:
            assert math.hypot(axis[1], axis[2]) >= 0.1  # the spec reader's rule


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [({"spread_deg": 0.0}, "spread 0.0"), ({"pulp_deg": (80.0, 30.0)}, "pulp range 80 30")],
)
def test_a_bad_space_names_its_field(kwargs, words):
    with pytest.raises(MjhandError, match=words):
        AxisSpace(**kwargs)


@pytest.fixture(scope="module")
def real():
    """Seed 0, 3 candidates, scored in this process by the real tests."""
    return run_axes(default_spec(), 3, space=AxisSpace(30.0))


def test_the_real_tests_put_today_s_axes_on_a_front_the_others_are_worse_than(real):
    # Seed 0, 3 candidates: today's axes (16/16 targets, every gesture), one (CMC flexion
    # nearer the wrist) that reaches no target and reads 6 gestures with a lower TOI, and a
    # set with no home pose. Scored by the contact IK with collisions, the card's
    # simulation and the gesture checks.
    result = real
    today, worse, none = result.scores
    assert (today["reached"], today["clinical"], today["gestures"]) == (16, 0, 19)
    assert today["gestures_failed"] == []
    # The card fails and the pad faces away from the index (docs/kapandji.md).
    assert today["pinch"] == 0 and not today["card"] and today["pinch_deg"] > 90
    assert result.candidates[1].cmc_order == "flex_abd"
    assert worse["reached"] < 16 and worse["gestures"] < 19 and worse["toi"] < today["toi"]
    assert "ok" in worse["gestures_failed"]
    assert none == {"note": "no home pose", "seconds": none["seconds"]}
    assert result.front == (0,)
    assert result.reference["on_front"] and result.reference["dominated_by"] == []


def test_a_dask_cluster_scores_the_same_as_this_process(real):
    with Runner(2, scheduler="local") as runner:
        remote = run_axes(default_spec(), 2, space=AxisSpace(30.0), runner=runner)

    def timeless(score):
        return {k: v for k, v in score.items() if not k.endswith("seconds")}

    assert [timeless(s) for s in remote.scores] == [timeless(s) for s in real.scores[:2]]


def _gap(a: AxisCandidate, b: AxisCandidate) -> float:
    axes = sum(1.0 - float(np.dot(u, v)) for u, v in zip(a.axes(), b.axes(), strict=True))
    return axes + abs(a.pulp_deg - b.pulp_deg) / 90.0 + (a.cmc_order != b.cmc_order)


def _planted(best: AxisCandidate, opposable: AxisCandidate):
    """A scorer whose answer is known: the nearer a candidate's axes and pulp to ``best``,
    the better on every objective (``best`` scores 16, 10 and a TOI of 1), except that
    ``opposable`` has the highest TOI, 2: the front is exactly those two."""

    def score(task):
        c = spec_candidate(task.spec)
        gap = _gap(c, best)
        return task.k, {
            "reached": round(16 * math.exp(-3 * gap)),
            "clinical": round(10 * math.exp(-3 * gap)),
            "pinch": int(gap < 0.05),
            "gestures": round(19 * math.exp(-3 * gap)),
            "positions": [],
            "toi": 2.0 if _gap(c, opposable) < 1e-9 else round(math.exp(-gap), 6),
            "rsd_percent": 0.0,
            "pinch_deg": 0.0,
            "position1_mm": 0.0,
            "seconds": 0.0,
        }

    return score


def test_the_search_recovers_a_planted_best_set_and_resumes_from_its_journal(tmp_path, monkeypatch):
    spec, space = default_spec(), AxisSpace(40.0)
    drawn = space.candidates(spec, 12, seed=5)
    monkeypatch.setattr(axes_module, "axis_task", _planted(drawn[7], drawn[3]))
    journal = tmp_path / "journal.sqlite"
    first = run_axes(spec, 12, space=space, settings=KapandjiSettings(seed=5), journal=journal)
    assert first.front == (3, 7)
    assert first.computed == 12
    assert not first.reference["on_front"]
    assert first.reference["dominated_by"][0]["k"] == 7
    # The targets first: 7 (16/16) is chosen over 3, whose TOI is the front's highest.
    assert first.chosen == 7 and first.as_dict()["chosen"]["goal"]["targets"]
    again = run_axes(spec, 12, space=space, settings=KapandjiSettings(seed=5), journal=journal)
    assert again.computed == 0 and again.scores == first.scores and again.front == (3, 7)
    more = run_axes(spec, 15, space=space, settings=KapandjiSettings(seed=5), journal=journal)
    assert more.computed == 3 and more.scores[:12] == first.scores
    paths = write_axes(more, tmp_path / "out")
    assert [p.name for p in paths] == ["candidates.csv", "front.csv", "front.json", "front.png"]
    lines = (tmp_path / "out" / "front.csv").read_text().splitlines()
    assert [line.split(",")[:5] for line in lines[1:]] == [
        ["3", "true", "0", "0", "0"],
        ["7", "true", "16", "10", "1"],
    ]


def test_local_rounds_close_in_on_a_planted_best_the_first_round_misses(monkeypatch, tmp_path):
    spec, space = default_spec(), AxisSpace(40.0)
    # A best set no round draws exactly, and a far one with the highest TOI.
    best = space.around(spec_candidate(spec), np.random.default_rng(99), 40.0, "abd_flex")
    far = AxisCandidate((0.0, 0.0), (90.0, 0.0), (-90.0, 0.0), 45.0, "flex_abd")
    monkeypatch.setattr(axes_module, "axis_task", _planted(best, far))
    one = run_axes(spec, 20, space=space, settings=KapandjiSettings(seed=5))
    journal = tmp_path / "journal.sqlite"
    two = run_axes(
        spec, 20, space=space, rounds=2, settings=KapandjiSettings(seed=5), journal=journal
    )
    three = run_axes(
        spec, 20, space=space, rounds=3, settings=KapandjiSettings(seed=5), journal=journal
    )
    # A third round extends the two-round journal: only its own 20 are scored.
    assert three.computed == 20 and three.scores[:40] == two.scores
    assert three.candidates[:20] == one.candidates and three.rounds == 3
    assert len(three.candidates) == 60
    gaps = [_gap(c, best) for c in three.candidates]
    nearest_first = min(gaps[:20])
    nearest = int(np.argmin(gaps))
    assert nearest >= 20 and gaps[nearest] < 0.5 * nearest_first
    assert three.front == (nearest,)  # nearer is better on every objective
    assert three.chosen == nearest
    # Round r draws within 40 / 2**r deg of the front so far, keeping its CMC order.
    centre = one.candidates[one.front[0]]
    for c in three.candidates[20:40]:
        assert c.cmc_order == centre.cmc_order
        for name in ("cmc_abd", "cmc_flex", "mcp"):
            (az, el), (az0, el0) = getattr(c, name), getattr(centre, name)
            assert abs((az - az0 + 180) % 360 - 180) <= 20.0 + 1e-9
            assert abs(el - el0) <= 20.0 + 1e-9
        assert abs(c.pulp_deg - centre.pulp_deg) <= 20.0 + 1e-9


def test_cli_refuses_a_pulp_range_upside_down_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["thumb-axes", "--pulp", "80", "30", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "mjhand thumb-axes: error: --pulp 80 30: LO above HI; accepted: LO <= HI, in 0..90 deg"
    ]
    assert not out.exists()


def test_the_documented_clinical_8_thumb_scores_what_the_docs_say():
    # docs/kapandji.md and docs/thumb_axes/clinical_8.toml: a thumb of the local search
    # reaching clinical positions 1-8 with the pad facing the index, at 9 of the 16 targets.
    from mjhand.metrics.kapandji import run_kapandji
    from mjhand.model import build_model
    from mjhand.spec import load_hand_spec
    from tests.conftest import REPO

    spec = load_hand_spec(REPO / "docs" / "thumb_axes" / "clinical_8.toml")
    model = build_model(spec).compile(scene=True)
    result = run_kapandji(model)
    assert (result.kapandji_score, result.reached) == (8, 9)
    first = dict(result.clinical)[1]
    assert axes_module._pinch_deg(model, spec, first.q) <= axes_module.PINCH_CONE_DEG
