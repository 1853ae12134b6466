"""The README and the docs/ pages stay true: the Quickstart is what CI runs, the figures
are measured ones, the links lead somewhere and the Python example runs."""

import re

import numpy as np

from mjhand.build import summarize
from mjhand.units import mm_from_m
from tests.conftest import REPO

README = (REPO / "README.md").read_text()
DOCS = REPO / "docs"


def _page(name: str) -> str:
    return (DOCS / name).read_text()


def _quickstart_commands() -> list[str]:
    section = README.split("## Quickstart", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```sh\n(.*?)\n```", section, flags=re.S)


def test_quickstart_has_two_commands_and_ci_runs_the_second_verbatim():
    commands = _quickstart_commands()
    assert len(commands) == 2 and all("\n" not in c for c in commands)
    assert "mjhand design" in commands[0] and "pytest" in commands[1]
    ci_lines = (REPO / ".ci" / "run").read_text().splitlines()
    assert commands[1] in ci_lines


def test_readme_figures_are_the_measured_ones(hand):
    summary = summarize(hand)
    assert f"| mass | {summary.mass_kg * 1000:.1f} g |" in README
    assert f"| {summary.length_mm:.1f} mm |" in README
    assert f"| {summary.breadth_mm:.1f} mm |" in README
    model_page = _page("model.md")
    assert f"| mass | {summary.mass_kg * 1000:.1f} g |" in model_page
    tops = ", ".join(f"{name} {mm_from_m(z):.1f}" for name, z in hand.geometry.flexed_tops.items())
    assert tops + " mm" in model_page


def test_readme_headline_figures_are_the_measured_ones(spec, default_kapandji):
    """The README's Kapandji and TOI lines, at the paper's base, as measured.

    Mutation checked: the README's TOI 0.201 -> 0.202 fails here."""
    from mjhand.metrics.opposability import Opposability
    from mjhand.model.geometry import hand_geometry

    result = default_kapandji
    toi = Opposability(hand_geometry(spec)).measure(*spec.thumb.base_mm, spec.thumb.theta_z_deg)
    text = " ".join(README.split("## Headline figures", 1)[1].split("\n## ", 1)[0].split())
    assert (
        f"45 deg: **{result.reached}/16** targets; clinical score {result.kapandji_score}/10"
        in text
    )
    assert f"**TOI** at the paper's base: **{toi.toi:.3f}**" in text


def _section(page: str, title: str) -> str:
    """The ``## title`` section of ``docs/page``, or the whole page if ``# title`` heads it."""
    text = _page(page)
    if text.startswith(f"# {title}\n"):
        return text
    return text.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]


def test_every_link_leads_to_a_file_and_every_doc_page_is_linked():
    """Relative links of the README, ARCHITECTURE.md and docs/ pages name files that exist
    (and ``#anchors`` headings that exist); every docs/ page is linked from one of them.

    Mutation checked: a link to ``docs/grasp.md`` (the page is ``grasps.md``) fails here."""
    pages = [REPO / "README.md", REPO / "ARCHITECTURE.md", *sorted(DOCS.glob("*.md"))]
    linked = set()
    for page in pages:
        for target in re.findall(r"\]\(([^)\s]+)\)", page.read_text()):
            if re.match(r"[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            file = (page.parent / path).resolve() if path else page
            assert file.exists(), f"{page.name}: link {target}: no such file"
            linked.add(file)
            if anchor and file.suffix == ".md":
                headings = re.findall(r"^#+ (.*)$", file.read_text(), flags=re.M)
                slugs = {re.sub(r"[^a-z0-9 -]", "", h.lower()).replace(" ", "-") for h in headings}
                assert anchor in slugs, f"{page.name}: link {target}: no such heading"
    assert set(DOCS.glob("*.md")) <= {f for f in linked}, "a docs/ page no page links to"


def test_readme_python_example_runs():
    """The Python API example runs as written and its Kapandji line holds (16/16)."""
    (block,) = re.findall(r"```python\n(.*?)\n```", README, flags=re.S)
    scope: dict = {}
    exec(compile(block, "README.md", "exec"), scope)
    assert scope["result"].reached == 16
    assert all(p.shape == (1000, 3) for p in scope["sites"].values())


def test_readme_toi_figures_are_the_measured_ones(spec):
    """TOI, sigma_r, the per-finger volumes and d_t of the paper's base, and the TOI and
    sigma_r of each base of the search's top-10 table, as ``Opposability`` measures them.

    Mutations checked: the cell volume ``cell_mm**2`` in ``Opposability.measure`` and a
    README TOI changed in its last digit (0.2398 -> 0.2397) each fail this test.
    """
    from mjhand.metrics.opposability import Opposability
    from mjhand.model.geometry import hand_geometry

    measure = Opposability(hand_geometry(spec))
    toi = measure.measure(*spec.thumb.base_mm, spec.thumb.theta_z_deg)
    text = _section("kapandji.md", "Thumb Opposability Index")
    assert f"**TOI {toi.toi:.3f}**" in text
    assert f"relative standard\ndeviation of **{toi.rsd_percent:.1f} %**" in text
    volumes = ", ".join(f"{f} {v:,.0f}" for f, v in toi.per_finger_mm3.items())
    assert f"({volumes} mm^3;" in " ".join(text.split()).replace("( ", "(")
    assert f"d_t the thumb length, {toi.thumb_length_mm:.1f} mm" in " ".join(text.split())
    search = _section("search.md", "Thumb-base search")
    assert f"45 deg has TOI {toi.toi:.3f}" in " ".join(search.split())
    rows = re.findall(
        r"^\| (\d+) \| (-?\d+) \| (-?\d+) \| (-?\d+) \| (\d+) \| (0\.\d{4}) \| ([\d.]+) \|$",
        search,
        flags=re.M,
    )
    assert [int(r[0]) for r in rows] == list(range(1, 11))
    shown = [(float(r[5]), float(r[6])) for r in rows]
    measured = [measure.measure(*map(float, r[1:5])) for r in rows]
    assert [f"{t:.4f}" for t, _ in shown] == [f"{m.toi:.4f}" for m in measured]
    assert [f"{s:.1f}" for _, s in shown] == [f"{m.rsd_percent:.1f}" for m in measured]
    assert [t for t, _ in shown] == sorted((t for t, _ in shown), reverse=True)


def test_readme_kapandji_figures_are_the_measured_ones(default_kapandji):
    """The Kapandji section: the pass (16/16, both criteria), the per-target error table
    (within its 0.01 mm rounding), the ranges stated for seed 0, the clinical score and the
    clinical positions' misses.

    Mutations checked: ``IKSettings.converge`` 0.25 -> 0.9 mm (errors grow past the
    table's) and a README error 0.29 -> 0.39 each fail this test.
    """
    result = default_kapandji
    text = " ".join(_section("kapandji.md", "Kapandji test").split())
    assert result.passed and result.reached == 16 and result.paper_reached == 16
    assert "45 deg passes: 16/16**, and 16/16 by the paper's criterion" in text
    table = {
        m[0]: [float(v) for v in m[1:]]
        for m in re.findall(
            r"\| (index|middle|ring|little) \| ([\d.]+) mm \| ([\d.]+) mm \| ([\d.]+) mm \| "
            r"([\d.]+) mm \|",
            text,
        )
    }
    assert list(table) == ["index", "middle", "ring", "little"]
    positions = ("mcp", "pip", "dip", "tip")
    for t in result.targets:
        stated = table[t.finger][positions.index(t.position)]
        assert abs(stated - t.error_mm) <= 0.005 + 1e-9, (t.site, stated, t.error_mm)
    errors = [t.error_mm for t in result.targets]
    assert "errors 0.02 to 0.30 mm, smallest distance -0.45 mm" in text
    assert 0.015 <= min(errors) and max(errors) < 0.305
    assert f"{min(t.min_distance_mm for t in result.targets):.2f}" == "-0.45"
    assert "the opposed finger flexed 0 to 41 deg" in text
    flexion = [t.q_finger_deg for t in result.targets]
    assert min(flexion) >= 0.0 and round(max(flexion)) == 41
    clinical = dict(result.clinical)
    reached = [p for p, r in clinical.items() if r.reached]
    assert reached == list(range(3, 10)) and result.kapandji_score == 0
    assert "**Clinical score: 0/10** (positions 3-9 reached; 1, 2 and 10 not)" in text
    stops = f"The IK stops {clinical[1].error_mm:.1f} and {clinical[2].error_mm:.1f} mm short"
    assert stops in text
    assert f"missed by {clinical[10].error_mm:.2f} mm" in text


def test_readme_home_pose_is_the_models(scene_model):
    """The model section's home pose of the child hand: cmc_abd 70, cmc_flex 90, mcp 30 deg.

    Mutation checked: ``HOME_STEP_DEG`` 10 -> 15 in mjhand.model.home moves the pose (to another
    grid) and fails this test."""
    home = scene_model.key("home").qpos
    angles = [
        round(float(np.degrees(home[scene_model.joint(f"thumb_{j}").qposadr[0]])))
        for j in ("cmc_abd", "cmc_flex", "mcp")
    ]
    stated = "that is cmc_abd {}, cmc_flex {}, mcp {} deg".format(*angles)
    assert stated in " ".join(_section("model.md", "Frames, joints and geometry").split())
