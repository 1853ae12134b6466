"""The report page (mjhand.report.document and its sections): every section, link and number
checked against summary.json; missing, failed and malformed parts as notes; each label, column
and verdict."""

import copy
import json
from html.parser import HTMLParser
from pathlib import Path

import pytest

from mjhand import report

# The fixtures base_summary and summary, found by pytest here (hence F401, and F811 where a
# test takes one).
from tests.report.pages import base_summary, check_page, section_markup, summary  # noqa: F401


def test_the_report_shows_every_section_link_and_number(summary, tmp_path):  # noqa: F811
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
        "grasps.0.per_chain_contacts.thumb",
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
    assert len(copies) == 10
    assert {"grasps-can.png", "grasps-phone.png"} <= set(copies)
    assert all(not link.startswith("..") for link in reader.links if link.endswith(".png"))
    page = index.read_text()
    assert page.count("<svg") == 1 and "<script" not in page
    assert 'data-key="toi.per_finger_mm3.index"' in section_markup(page, "opposability")
    assert "../summary.json" in reader.links
    # The JSON is the summary, numpy values and all.
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert saved["hand"]["flexed_tip_z_mm"]["index"] == pytest.approx(-11.4)
    assert saved["kapandji"] == summary["kapandji"]


def test_missing_and_failed_parts_render_as_notes(summary, tmp_path):  # noqa: F811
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
    assert "Not run" in section_markup(page, "search")
    assert 'data-key="placement.thumb_base.theta_deg"' in section_markup(page, "search")
    kapandji = section_markup(page, "kapandji")
    assert "Failed" in kapandji and 'data-key="kapandji.error"' in kapandji
    assert "Not run" in section_markup(page, "gestures")
    grasps = section_markup(page, "grasps")
    assert 'data-key="grasps.0.failure"' in grasps and 'data-key="grasps.1.error"' in grasps
    assert "image not available" in section_markup(page, "hand")
    overview = section_markup(page, "summary")
    assert "no search ran" in overview
    assert 'Stages failed: <span class="name" data-name="kapandji">' in overview


def test_a_malformed_section_is_a_note_not_a_crash(summary, tmp_path):  # noqa: F811
    summary["toi"] = {"toi": 0.2, "per_finger_mm3": "not a dict", "volumes_mm3": [1, 2]}
    summary["hand"] = "oops"
    index = report.write_report(summary, tmp_path)
    page = index.read_text()
    assert "could not be rendered" in section_markup(page, "hand")
    assert 'data-key="toi.toi"' in section_markup(page, "opposability")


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


def _off_the_paper(summary: dict) -> dict:  # noqa: F811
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
def test_each_label_shows_its_own_key_and_each_verdict_is_right(summary, tmp_path, moved):  # noqa: F811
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
