"""The design report: every section, link and number checked against summary.json."""

import copy
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from mjhand import __version__, report
from mjhand.build import summarize
from mjhand.gestures import GestureSolver, load_library
from mjhand.grasp import GraspResult
from mjhand.grasp.quality import GraspQuality
from mjhand.metrics.kapandji import run_kapandji, thumb_base_of
from mjhand.metrics.opposability import thumb_opposability
from mjhand.names import ACTUATOR_NAMES
from mjhand.paper import PAPER
from mjhand.units import mm_from_m


def _png(path: Path, colour: tuple[int, int, int], size: tuple[int, int] = (48, 64)) -> str:
    path.parent.mkdir(parents=True, exist_ok=True)
    image = np.zeros((*size, 3), dtype=np.uint8)
    image[:] = colour
    image[size[0] // 4 : size[0] // 2, size[1] // 4 : size[1] // 2] = 255
    iio.imwrite(path, image, extension=".png")
    return path.name


def _images(out: Path) -> dict:
    """Synthetic renders where the stages would put them (two share a file name)."""
    images = {"cameras": {}, "search": {}, "grasps": {}}
    for k, camera in enumerate(("front", "palm", "perspective")):
        _png(out / "renders" / "hand" / f"{camera}.png", (40 * k, 90, 160))
        images["cameras"][camera] = f"renders/hand/{camera}.png"
    _png(out / "renders" / "kapandji" / "contact_sheet.png", (200, 120, 40))
    images["kapandji_sheet"] = "renders/kapandji/contact_sheet.png"
    for name in ("toi_map", "status_map"):
        _png(out / "renders" / "search" / f"{name}.png", (30, 160, 90))
        images["search"][name] = f"renders/search/{name}.png"
    _png(out / "renders" / "gestures" / "gallery.png", (120, 60, 160))
    images["gesture_gallery"] = "renders/gestures/gallery.png"
    for obj in ("can", "phone"):
        # Both files are called grasp.png: the report must keep them apart.
        _png(out / "renders" / "grasps" / obj / "grasp.png", (160, 30, 30))
        images["grasps"][obj] = f"renders/grasps/{obj}/grasp.png"
    return images


def _grasps() -> list[dict]:
    held = GraspResult(
        object="can",
        passed=True,
        max_slip_mm=1.2345,
        max_slip_deg=0.87,
        final_slip_mm=0.9,
        contacts=7,
        normal_force_n=12.3456,
        per_finger_force_n={"index": 2.5, "middle": 2.25, "ring": 1.0, "little": 0.5, "thumb": 6.1},
        warnings={},
        failure=None,
        min_force_scale=0.3125,
        min_torque_nm=dict(zip(ACTUATOR_NAMES, np.linspace(0.05, 0.4, 7).tolist(), strict=True)),
        held=True,
        per_chain_contacts={"index": 1, "middle": 1, "ring": 1, "little": 1, "thumb": 3},
        quality=GraspQuality(0.2508, None, 2.3795, 7),
    )
    dropped = GraspResult(
        object="phone",
        passed=False,
        max_slip_mm=14.5,
        max_slip_deg=3.25,
        final_slip_mm=14.5,
        contacts=0,
        normal_force_n=0.0,
        per_finger_force_n={"index": 0.0, "thumb": 0.0},
        warnings={"mjWARN_BADQACC": 2},
        failure="slip 14.5 mm >= 5 mm at t = 2.75 s (lift)",
    )
    return [held.as_dict(), dropped.as_dict()]


@pytest.fixture(scope="module")
def base_summary(hand, scene_model) -> dict:
    """A realistic summary: the real library where it is cheap, the rest synthetic."""
    figures = summarize(hand)
    geometry = hand.geometry
    spec = geometry.spec
    solver = GestureSolver(scene_model)
    gestures, _ = load_library(scene_model)
    kapandji = run_kapandji(
        scene_model, targets=["index_tip", "middle_tip"], thumb_base=thumb_base_of(scene_model)
    )
    toi = thumb_opposability(geometry)
    row = {
        "x_mm": 12.0,
        "y_mm": 2.0,
        "z_mm": -5.0,
        "theta_deg": 45.0,
        "status": "pass",
        "reached": 16,
        "toi": toi.toi,
        "rsd_percent": toi.rsd_percent,
        "kept": True,
    }
    thumb = {"x_mm": 12.0, "y_mm": 2.0, "z_mm": -5.0, "theta_deg": 45.0}
    return {
        "mjhand_version": __version__,
        "spec": spec.name,
        "hand": {
            "name": figures.name,
            "dofs": figures.dofs,
            "joints": figures.joints,
            "actuators": figures.actuators,
            "mass_g": figures.mass_kg * 1000.0,
            "length_mm": figures.length_mm,
            "breadth_mm": figures.breadth_mm,
            # numpy scalars, as a caller may well pass them.
            "flexed_tip_z_mm": {f: mm_from_m(z) for f, z in geometry.flexed_tops.items()},
        },
        "paper": PAPER,
        "placement": {
            "fingers": {
                f.name: {"base_mm": list(f.base_mm), "orientation_deg": f.orientation_deg}
                for f in spec.fingers
            },
            "thumb_base": thumb,
            "source": "spec",
        },
        # Shaped as mjhand.search.SearchResult.as_dict(), plus the wall-clock time.
        "search": {
            "spec": spec.name,
            "space": {
                "x_mm": {"min": 8.0, "max": 16.0, "step": 2.0},
                "y_mm": {"min": 0.0, "max": 4.0, "step": 2.0},
                "z_mm": {"min": -7.0, "max": -3.0, "step": 2.0},
                "theta_deg": {"min": 30.0, "max": 60.0, "step": 15.0},
                "rsd_threshold_percent": 20.0,
            },
            "exact": False,
            "tol_mm": 1.0,
            "eps_mm": 0.5,
            "seed": 0,
            "rsd_threshold_percent": 20.0,
            "candidates": 135,
            "statuses": {"rejected": 100, "fail": 20, "pass": 9, "not_needed": 6},
            "best": {
                **row,
                "volumes_mm3": toi.as_dict()["volumes_mm3"],
                "per_finger_mm3": toi.as_dict()["per_finger_mm3"],
            },
            "top": [row, {**row, "x_mm": 14.0, "toi": 0.2012, "reached": 15}],
            "seconds": 1234.5678,
        },
        "kapandji": kapandji.as_dict(),
        "toi": toi.as_dict(),
        "gestures": [solver.check(gestures[name]).as_dict() for name in ("ok", "pointing")],
        "grasps": _grasps(),
        "checks": {
            "kapandji": kapandji.passed,
            "balance": True,
            "gestures": True,
            "grasps": False,
            "model": True,
        },
        "images": {},
        "seconds": {"build": 0.25, "kapandji": 61.5, "search": 1234.5678},
    }


@pytest.fixture()
def summary(base_summary, tmp_path) -> dict:
    out = copy.deepcopy(base_summary)
    out["images"] = _images(tmp_path)
    return out


class _Reader(HTMLParser):
    """What a test needs of the page: ids, links, marked values, and the text around them."""

    def __init__(self):
        super().__init__()
        self.ids: set[str] = set()
        self.h2_ids: list[str] = []
        self.links: list[str] = []
        self.values: list[tuple[str, str]] = []
        self.names: list[tuple[str, str]] = []
        self.plain: list[str] = []
        self._marked: tuple[str, str, str, list[str]] | None = None
        self._style = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        assert self._marked is None, f"<{tag}> inside a marked element"
        if "id" in attrs:
            assert attrs["id"] not in self.ids, f"duplicate id {attrs['id']}"
            self.ids.add(attrs["id"])
            if tag == "h2":
                self.h2_ids.append(attrs["id"])
        if tag == "img":
            self.links.append(attrs["src"])
        if tag == "a":
            self.links.append(attrs["href"])
        if tag in ("script", "link", "iframe", "object"):
            raise AssertionError(f"<{tag}> in a self-contained page")
        if "data-key" in attrs:
            self._marked = (tag, "key", attrs["data-key"], [])
        elif "data-name" in attrs:
            self._marked = (tag, "name", attrs["data-name"], [])
        self._style = tag == "style"

    def handle_endtag(self, tag):
        if self._marked is not None and tag == self._marked[0]:
            _, kind, path, text = self._marked
            (self.values if kind == "key" else self.names).append((path, "".join(text)))
            self._marked = None
        self._style = False

    def handle_data(self, data):
        if self._marked is not None:
            self._marked[3].append(data)
        elif not self._style:
            self.plain.append(data)


def _at(data, path: str):
    for part in path.split("."):
        data = data[int(part)] if isinstance(data, list) else data[part]
    return data


def check_page(index: Path) -> _Reader:
    """Sections, links, and every marked value against summary.json; return the parse."""
    reader = _Reader()
    reader.feed(index.read_text(encoding="utf-8"))
    reader.close()
    assert reader.h2_ids == [section for section, _ in report.SECTIONS]
    for link in reader.links:
        assert not re.match(r"[a-z]+:", link), f"{link}: not a relative link"
        if link.startswith("#"):
            assert link[1:] in reader.ids, f"{link}: no such id"
        else:
            assert (index.parent / link).is_file(), f"{link}: no such file"
    saved = json.loads((index.parent.parent / report.SUMMARY_FILE).read_text())
    assert reader.values
    for path, shown in reader.values:
        assert shown == report.fmt(_at(saved, path)), path
    for path, shown in reader.names:
        _at(saved, path)
        assert shown == path.rsplit(".", 1)[-1]
    # The page's own words hold no numbers: every digit shown is a marked summary value.
    plain = "".join(reader.plain)
    assert not re.search(r"[0-9]", plain), re.findall(r".{0,30}[0-9].{0,30}", plain, re.S)
    assert "could not be rendered" not in plain, plain
    return reader


def _section(page: str, section: str) -> str:
    """The markup of one section, from its <h2> to the next section."""
    start = page.index(f'<h2 id="{section}">')
    end = page.find("<section>", start)
    return page[start : len(page) if end < 0 else end]


def test_the_report_shows_every_section_link_and_number(summary, tmp_path):
    index = report.write_report(summary, tmp_path)
    assert index == tmp_path / "report" / "index.html"
    reader = check_page(index)
    keys = {path for path, _ in reader.values}
    assert {
        "kapandji.reached",
        "kapandji.targets.1.error_mm",
        "toi.toi",
        "paper.toi",
        "toi.rsd_percent",
        "toi.per_finger_mm3.little",
        "grasps.0.max_slip_mm",
        "grasps.0.held",
        "grasps.0.quality.epsilon_l1",
        "grasps.0.quality.epsilon_linf",
        "grasps.0.quality.volume",
        "grasps.0.contacts_per_chain.thumb",
        "grasps.0.min_torque_nm.thumb_curl",
        "grasps.1.failure",
        "gestures.1.dynamic.settle_s",
        "search.statuses.not_needed",
        "search.space.theta_deg.step",
        "search.best.per_finger_mm3.ring",
        "search.top.1.toi",
        "search.best.theta_deg",
        "placement.fingers.little.base_mm.2",
        "paper.finger_bases.index.orientation_deg",
        "hand.flexed_tip_z_mm.index",
        "checks.grasps",
    } <= keys
    # The images are copies inside the report, one per summary entry, each linked.
    copies = sorted(p.name for p in (index.parent / "images").iterdir())
    assert len(copies) == 9
    assert {"grasps-can.png", "grasps-phone.png"} <= set(copies)
    assert all(not link.startswith("..") for link in reader.links if link.endswith(".png"))
    page = index.read_text()
    assert page.count("<svg") == 1 and "<script" not in page
    assert 'data-key="toi.per_finger_mm3.index"' in _section(page, "opposability")
    assert "../summary.json" in reader.links
    # The JSON is the summary, numpy values and all.
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert saved["hand"]["flexed_tip_z_mm"]["index"] == pytest.approx(-11.4)
    assert saved["kapandji"] == summary["kapandji"]


def test_missing_and_failed_parts_render_as_notes(summary, tmp_path):
    summary["search"] = None
    del summary["images"]["search"]
    summary["kapandji"] = {"error": "IK diverged"}
    summary["gestures"] = []
    summary["grasps"] = [summary["grasps"][1], {"object": "mug", "error": "no such scenario"}]
    summary["images"]["cameras"]["side"] = "renders/hand/side.png"  # never written
    del summary["images"]["gesture_gallery"]
    summary["checks"]["kapandji"] = False
    index = report.write_report(summary, tmp_path)
    check_page(index)
    page = index.read_text()
    assert "Not run" in _section(page, "search")
    assert 'data-key="placement.thumb_base.theta_deg"' in _section(page, "search")
    kapandji = _section(page, "kapandji")
    assert "Failed" in kapandji and 'data-key="kapandji.error"' in kapandji
    assert "Not run" in _section(page, "gestures")
    grasps = _section(page, "grasps")
    assert 'data-key="grasps.0.failure"' in grasps and 'data-key="grasps.1.error"' in grasps
    assert "image not available" in _section(page, "hand")
    overview = _section(page, "summary")
    assert "no search ran" in overview
    assert 'Stages failed: <span class="name" data-name="kapandji">' in overview


def test_a_malformed_section_is_a_note_not_a_crash(summary, tmp_path):
    summary["toi"] = {"toi": 0.2, "per_finger_mm3": "not a dict", "volumes_mm3": [1, 2]}
    summary["hand"] = "oops"
    index = report.write_report(summary, tmp_path)
    page = index.read_text()
    assert "could not be rendered" in _section(page, "hand")
    assert 'data-key="toi.toi"' in _section(page, "opposability")


def _leftovers(out: Path) -> list[str]:
    return sorted(p.name for p in out.iterdir() if p.name.startswith("."))


def test_writing_again_replaces_the_report_and_leaves_no_temporary_files(summary, tmp_path):
    report.write_report(summary, tmp_path)
    stale = tmp_path / "report" / "images" / "stale.png"
    stale.write_bytes(b"old")
    summary["hand"]["name"] = "second_hand"
    index = report.write_report(summary, tmp_path)
    assert not stale.exists()
    assert 'data-key="hand.name">second_hand<' in index.read_text()
    assert json.loads((tmp_path / "summary.json").read_text())["hand"]["name"] == "second_hand"
    assert _leftovers(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["renders", "report", "summary.json"]
    check_page(index)


def test_an_interrupted_write_keeps_the_old_report(summary, tmp_path, monkeypatch):
    index = report.write_report(summary, tmp_path)
    before = index.read_text()
    saved = (tmp_path / "summary.json").read_text()

    def interrupted(*_):
        raise KeyboardInterrupt

    monkeypatch.setattr(report, "_render_html", interrupted)
    summary["hand"]["name"] = "never_written"
    with pytest.raises(KeyboardInterrupt):
        report.write_report(summary, tmp_path)
    assert index.read_text() == before
    assert (tmp_path / "summary.json").read_text() == saved
    assert _leftovers(tmp_path) == []


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (None, "n/a"),
        (True, "yes"),
        (False, "no"),
        (7, "7"),
        (45.0, "45"),
        (59.3, "59.3"),
        (-7.27, "-7.27"),
        (0.228162, "0.2282"),
        (21792.0, "21792"),
        (9999.7, "10000"),
        (-0.0, "0"),
        (0.0004, "4.00e-04"),
        (float("inf"), "inf"),
        ("ok", "ok"),
    ],
)
def test_fmt(value, text):
    assert report.fmt(value) == text


class _Tables(HTMLParser):
    """Every table of the page: (section, header texts, rows); a cell is its text, the
    data-key and data-name paths inside it, and its verdict ("yes"/"no"/"n/a") if any."""

    def __init__(self):
        super().__init__()
        self.tables: list[tuple[str, list[str], list[list[dict]]]] = []
        self._section = ""
        self._cell: dict | None = None
        self._row: list[dict] | None = None
        self._head = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "h2":
            self._section = attrs.get("id", "")
        elif tag == "table":
            self.tables.append((self._section, [], []))
        elif tag in ("thead", "tbody"):
            self._head = tag == "thead"
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = {"text": "", "keys": [], "names": [], "verdict": None}
        if self._cell is not None:
            for attr, kind in (("data-key", "keys"), ("data-name", "names")):
                if attr in attrs:
                    self._cell[kind].append(attrs[attr])
            if "verdict" in (attrs.get("class") or "").split():
                self._cell["verdict"] = ""

    def handle_data(self, data):
        if self._cell is not None:
            self._cell["text"] += data
            if self._cell["verdict"] == "":
                self._cell["verdict"] = data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None and self._row is not None:
            self._row.append(self._cell)
            self._cell = None
        elif tag == "tr" and self._row is not None:
            _, header, rows = self.tables[-1]
            if self._head:
                header.extend(c["text"] for c in self._row)
            else:
                rows.append(self._row)
            self._row = None


def _tables(index: Path) -> list[tuple[str, list[str], list[list[dict]]]]:
    parser = _Tables()
    parser.feed(index.read_text(encoding="utf-8"))
    return parser.tables


# Tables whose rows are labelled in words: label (its start) -> the keys its row shows.
ROW_LABELS = {
    "length, wrist to extended middle tip": ["hand.length_mm", "paper.length_mm"],
    "mass [g]": ["hand.mass_g", "paper.mass_g_max"],
    "degrees of freedom": ["hand.dofs", "paper.dofs"],
    "hinge joints": ["hand.joints"],
    "position actuators": ["hand.actuators"],
    "breadth across the finger bases": ["hand.breadth_mm"],
    "TOI": ["toi.toi", "paper.toi"],
    "σr, balance": ["toi.rsd_percent", "search.rsd_threshold_percent"],
    "dt, thumb length": ["toi.thumb_length_mm"],
    "grid cell": ["toi.cell_mm"],
    "samples per thumb DoF": ["toi.thumb_samples"],
    "samples along each finger": ["toi.finger_samples"],
    "candidates": ["search.candidates"],
    "exact": ["search.exact"],
    "Kapandji tolerance": ["search.tol_mm"],
    "accepted penetration": ["search.eps_mm"],
    "σr threshold": ["search.rsd_threshold_percent"],
    "seed": ["search.seed"],
    "time [s]": ["search.seconds"],
}
# Tables with a header: column header -> the last part(s) of the key its cells show.
COLUMN_KEYS = {
    "reached": "reached",
    "error [mm]": "error_mm",
    "min distance [mm]": "min_distance_mm",
    "paper criterion": "paper_criterion.passed",
    "x [mm]": "x_mm",
    "y [mm]": "y_mm",
    "z [mm]": "z_mm",
    "θz [deg]": "theta_deg",
    "status": "status",
    "Kapandji targets reached": "reached",
    "TOI": "toi",
    "σr [%]": "rsd_percent",
    "kept": "kept",
    "passed": "passed",
    "max slip [mm]": "max_slip_mm",
    "max turn [deg]": "max_slip_deg",
    "final slip [mm]": "final_slip_mm",
    "contacts": "contacts",
    "normal force [N]": "normal_force_n",
    "min force scale": "min_force_scale",
    "settles in [s]": "dynamic.settle_s",
    "hold error [deg]": "dynamic.max_error_deg",
    "MuJoCo warnings": "dynamic.warnings",
    "min geom distance [mm]": "kinematic.min_distance_mm",
}


def _expected_verdicts(s: dict) -> dict[str, str]:
    """The verdict each figure row should show, computed here from the summary alone:
    the paper's length within a tenth, mass below its maximum, the same DoFs, and every
    base coordinate and angle within 0.05 of the paper's table."""
    hand, paper = s["hand"], s["paper"]

    def yes(ok: bool) -> str:
        return "yes" if ok else "no"

    out = {
        "length, wrist to extended middle tip": yes(
            abs(hand["length_mm"] - paper["length_mm"]) <= 0.1 * paper["length_mm"]
        ),
        "mass [g]": yes(hand["mass_g"] < paper["mass_g_max"]),
        "degrees of freedom": yes(hand["dofs"] == paper["dofs"]),
    }
    for name, ours in s["placement"]["fingers"].items():
        theirs = paper["finger_bases"][name]
        a = [*ours["base_mm"], ours["orientation_deg"]]
        b = [*theirs["base_mm"], theirs["orientation_deg"]]
        out[name] = yes(all(abs(x - y) <= 0.05 for x, y in zip(a, b, strict=True)))
    keys = ("x_mm", "y_mm", "z_mm", "theta_deg")
    ours, theirs = s["placement"]["thumb_base"], paper["thumb_base"]
    out["thumb"] = yes(all(abs(ours[k] - theirs[k]) <= 0.05 for k in keys))
    return out


def _off_the_paper(summary: dict) -> dict:
    """The summary with every verdict row moved to the other side of its criterion, each by
    a different amount so that a row showing another row's verdict would be caught."""
    s = copy.deepcopy(summary)
    s["hand"]["length_mm"] = 133.0  # 13 mm from 120: outside a tenth
    s["hand"]["dofs"] = 6
    s["placement"]["fingers"]["ring"]["base_mm"][1] += 0.06
    s["placement"]["fingers"]["little"]["orientation_deg"] += 0.5
    s["placement"]["thumb_base"]["theta_deg"] = 50.0
    return s


@pytest.mark.parametrize("moved", [False, True], ids=["as_built", "off_the_paper"])
def test_each_label_shows_its_own_key_and_each_verdict_is_right(summary, tmp_path, moved):
    """Every labelled row shows the figure its label names, every column the key its header
    names, and every "meets the paper" / "same as the paper" cell the verdict computed here.

    Mutations checked: the mass row showing ``_verdict(length_ok)``, the mass row showing
    ``p.v("hand", "length_mm")``, and the placement rows comparing each finger with the
    paper's index base: each fails this test.
    """
    s = _off_the_paper(summary) if moved else summary
    index = report.write_report(s, tmp_path)
    check_page(index)
    expected = _expected_verdicts(json.loads((tmp_path / report.SUMMARY_FILE).read_text()))
    if moved:
        assert sorted(k for k, v in expected.items() if v == "no") == [
            "degrees of freedom",
            "length, wrist to extended middle tip",
            "little",
            "ring",
            "thumb",
        ]
    else:
        assert set(expected.values()) == {"yes"}
    labelled, verdicts, columns = set(), {}, 0
    for section, header, rows in _tables(index):
        for row in rows:
            label = row[0]["text"].strip()
            keys = [k for cell in row for k in cell["keys"]]
            # A row labelled by a summary key shows only figures of that entry.
            if len(row[0]["names"]) == 1 and not row[0]["keys"]:
                part = row[0]["names"][0].rsplit(".", 1)[-1]
                name = row[0]["names"][0]
                assert all(part in k.split(".") for k in keys), (section, name, keys)
            if not row[0]["keys"] and not row[0]["names"] and label != "thumb":
                (match,) = [k for k in ROW_LABELS if label.startswith(k)]
                assert keys == ROW_LABELS[match], (section, label, keys)
                labelled.add(match)
            for cell in row:
                if cell["verdict"] is not None:
                    key = next(k for k in expected if label.startswith(k))
                    assert cell["verdict"] == expected[key], (section, label)
                    verdicts[key] = cell["verdict"]
            # Record tables (a row per target, base, grasp, gesture): each column's key.
            for title, cell in zip(header, row if row[0]["keys"] else [], strict=False):
                if title in COLUMN_KEYS and cell["keys"]:
                    columns += 1
                    (key,) = cell["keys"]
                    assert key.endswith("." + COLUMN_KEYS[title]), (section, title, key)
    assert labelled == set(ROW_LABELS)
    assert verdicts == expected
    assert columns > 40
