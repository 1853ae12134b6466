"""mjhand design end to end: another hand size on a reduced space, interruption, bad sizes."""

import sqlite3

import mujoco
import pytest

import mjhand.design
from mjhand.design import STAGES, DesignOptions, run_design
from mjhand.search import parse_space
from tests.conftest import run_cli
from tests.report.pages import check_page

# A handful of bases around the scaled default's centre, for a 180 x 80 mm hand.
TINY = """
x_mm = { min = 12.0, max = 20.0, step = 8.0 }
y_mm = { min = 0.0, max = 6.0, step = 6.0 }
z_mm = { min = -8.0, max = -8.0, step = 1.0 }
theta_deg = { min = 45.0, max = 45.0, step = 5.0 }
"""


def _options(lines):
    # The grasps' torque bisections and the videos are tested in tests/grasp/ and
    # tests/gestures/; here they would only cost time.
    return DesignOptions(
        space=parse_space(TINY),
        budget=2,
        workers=2,
        torque_margins=False,
        videos=False,
        axes_candidates=2,
        log=lines.append,
    )


@pytest.fixture(scope="module")
def other(tmp_path_factory):
    out = tmp_path_factory.mktemp("design") / "hand_180x80"
    lines: list[str] = []
    summary = run_design(out, length_mm=180.0, breadth_mm=80.0, options=_options(lines))
    return out, summary, lines


def test_another_hand_size_gives_a_model_that_steps_and_a_report(other):
    out, summary, lines = other
    assert summary["placement"]["source"] == "placed from length/breadth"
    assert summary["hand"]["length_mm"] == pytest.approx(180.0, abs=0.5)
    assert summary["hand"]["dofs"] == 7
    model = mujoco.MjModel.from_xml_path(str(out / "model" / "scene.xml"))
    assert model.nu == 7
    assert summary["checks"]["model"] and summary["model_check"]["warnings"] == 0
    # One line per stage, in order.
    stage_lines = [line for line in lines if line.startswith("[")]
    assert [line.split("]")[0] + "]" for line in stage_lines] == [
        f"[{k}/{len(STAGES)}]" for k in range(1, len(STAGES) + 1)
    ]
    assert set(summary["seconds"]) == set(STAGES)
    check_page(out / "report" / "index.html")
    assert summary["search"]["candidates"] == 4
    # The thumb-axis search ran at the chosen base: its front, files and report section.
    axes = summary["thumb_axes"]
    assert axes["candidates"] == 2 and axes["reference"]["k"] == 0
    assert {"front.csv", "front.json", "front.png"} <= {
        p.name for p in (out / "thumb_axes").iterdir()
    }
    page = (out / "report" / "index.html").read_text()
    assert 'data-key="thumb_axes.front.0.reached"' in page
    assert 'data-key="thumb_axes.reference.k"' in page


def test_an_interrupted_run_keeps_the_old_report_and_reuses_the_search(other, monkeypatch):
    out, _, _ = other
    before = (out / "report" / "index.html").read_bytes()
    summary_before = (out / "summary.json").read_bytes()
    journal = out / "search" / "journal.sqlite"
    with sqlite3.connect(journal) as db:
        computed = db.execute("SELECT COUNT(*) FROM computed").fetchone()[0]

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    # Interrupted at the model stage, right after the search has read its journal back.
    monkeypatch.setattr(mjhand.design, "build_model_dir", interrupted)
    lines: list[str] = []
    with pytest.raises(KeyboardInterrupt):
        run_design(out, length_mm=180.0, breadth_mm=80.0, options=_options(lines))
    assert (out / "report" / "index.html").read_bytes() == before
    assert (out / "summary.json").read_bytes() == summary_before
    assert not [p.name for p in out.iterdir() if p.name.startswith(".")]
    with sqlite3.connect(journal) as db:
        assert db.execute("SELECT COUNT(*) FROM computed").fetchone()[0] == computed
    assert any("search" in line for line in lines)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--length", "-120", "--breadth", "60"], "argument --length: -120: out of range"),
        (["--length", "0", "--breadth", "60"], "argument --length: 0: out of range"),
        (["--length", "5", "--breadth", "2"], "argument --length: 5: out of range"),
        (["--length", "5000", "--breadth", "2500"], "argument --length: 5000: out of range"),
        (["--length", "nan", "--breadth", "60"], "argument --length: nan: out of range"),
        (["--length", "120", "--breadth", "80"], "breadth_mm / length_mm = 80 / 120"),
        (["--length", "120"], "--length and --breadth"),
        (["--length", "120", "--breadth", "60", "--spec", "x.toml"], "--spec"),
    ],
)
def test_bad_sizes_exit_2_with_one_line_and_write_nothing(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    status, err = run_cli(["design", "--out", str(out), *argv], capsys)
    assert status == 2
    assert err.count("\n") == 1 and message in err, err
    assert not out.exists()


@pytest.mark.parametrize(("failed", "status"), [(None, 0), ("grasps", 1), ("kapandji", 1)])
def test_the_design_command_exits_0_only_when_every_check_passes(
    tmp_path, monkeypatch, capsys, failed, status
):
    """``mjhand design``'s exit status follows the summary's checks (the run itself is
    replaced by a summary, so this costs nothing): 0 when all pass, 1 when any fails, and
    the closing lines name each check's verdict.

    Mutations checked: ``_design`` returning ``EXIT_OK`` unconditionally, and ``any``
    for ``all`` over the checks, both fail this test.
    """
    checks = {name: name != failed for name in ("model", "kapandji", "balance", "gestures")}
    checks["grasps"] = failed != "grasps"

    def fake_run_design(out, *args, **kwargs):
        return {
            "placement": {
                "thumb_base": {"x_mm": 12.0, "y_mm": 2.0, "z_mm": -5.0, "theta_deg": 45.0},
                "thumb_base_from": "the spec's base",
            },
            "checks": checks,
            "seconds": {"search": 1.0},
            "report": str(out / "report" / "index.html"),
        }

    monkeypatch.setattr(mjhand.design, "run_design", fake_run_design)
    from mjhand.cli import main

    assert main(["design", "--out", str(tmp_path / "out")]) == status
    out = capsys.readouterr().out
    for name, ok in checks.items():
        assert f"  {name:12s} {'pass' if ok else 'FAIL'}" in out


def test_the_design_goals_decide_the_grasp_verdict_and_the_lines_say_so():
    """The can and the phone (the design goals) held, the card and the mug not: the lines
    say the check passes and put the others apart as not part of it, never a bare FAILED
    before "grasps pass".

    Mutation checked: ``grasp_lines`` judging every scenario (``ok = all(g.passed for g in
    grasps)``) fails this test.
    """
    from types import SimpleNamespace

    from mjhand.design import grasp_lines

    grasps = [
        SimpleNamespace(object=name, design_goal=goal, passed=held)
        for name, goal, held in (
            ("can", True, True),
            ("phone", True, True),
            ("card", False, False),
            ("mug", False, False),
        )
    ]
    assert grasp_lines(grasps) == [
        "  design goals (decide the grasps check: pass): can held, phone held",
        "  the rest of the repertoire (reported, not part of the check): card NOT held, "
        "mug NOT held",
    ]
    grasps[1].passed = False
    assert grasp_lines(grasps)[0] == (
        "  design goals (decide the grasps check: FAIL): can held, phone NOT held"
    )
