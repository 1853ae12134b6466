"""The optimiser (differential evolution) is deterministic, writes the grid's format and
finds a base within 1 % of the grid's best."""

from mjhand.cli import main
from mjhand.search import parse_space
from mjhand.search.optimiser import run_optimiser
from tests.conftest import PADS, PADS_ARGS, SMALL_SPACE, same_search_outputs


def test_the_optimiser_is_deterministic_and_writes_the_same_format(tmp_path, space_file, capsys):
    outputs = []
    for k in range(2):
        out = tmp_path / f"de{k}"
        argv = ["search", "--space", str(space_file), "--out", str(out), "--method", "de"]
        argv += ["--generations", "1", "--population", "2", "--workers", "1", *PADS_ARGS]
        assert main(argv) == 0
        capsys.readouterr()
        outputs.append(out)
    assert same_search_outputs(*outputs)
    header = (outputs[0] / "candidates.csv").read_text().splitlines()[0]
    assert header.startswith("x_mm,y_mm,z_mm,theta_deg,status,reached,passed,toi,rsd_percent,kept")


def test_the_optimisers_best_is_within_1_percent_of_the_grids(spec, pads_search):
    """Differential evolution over the small space's box, on the pads test, finds a base
    whose TOI is at least 99 % of the grid's best (it may beat it: the box is continuous)
    and that passes the test; and it optimises: its last generation's passing bases have a
    higher mean TOI than its first's (random) ones.

    Mutation checked: the optimiser minimising +TOI for feasible bases (the sign of its
    objective flipped) fails the second assertion; the first alone it passes (the grid of
    the small space is coarse, and a random population already comes within 1 %).
    """
    grid = pads_search.best
    population = 5
    result = run_optimiser(
        spec, parse_space(SMALL_SPACE), generations=6, population=population, **PADS
    )
    assert result.best is not None and result.best.passed
    assert result.best.toi >= 0.99 * grid.toi, (result.best.base, result.best.toi, grid.toi)
    size = population * 4  # individuals per generation (4 dimensions)

    def mean_toi(rows):
        passing = [r.toi for r in rows if r.passed]
        assert passing, "a generation without a passing base"
        return sum(passing) / len(passing)

    assert mean_toi(result.rows[-size:]) > mean_toi(result.rows[:size])


def test_an_unknown_target_is_refused_before_any_work(spec, space_file):
    """As the grid does. Mutation checked: without the check, ``TARGETS.index`` raised a
    ValueError traceback once the reach screen was built."""
    import pytest

    from mjhand.errors import MjhandError
    from mjhand.search import load_space

    with pytest.raises(MjhandError, match="target 'typo' does not exist; accepted: index_mcp"):
        run_optimiser(spec, load_space(space_file), targets=("index_tip", "typo"))
