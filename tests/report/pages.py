"""What the report's tests share: a realistic summary with its images, and a check of a
written page's sections, links and every number against summary.json.

Imported as ``report.pages`` (``tests/`` is on the path through ``tests/conftest.py``), also by
``tests/test_design.py``; the fixtures are imported by name into the test modules that use them.
"""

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
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.metrics.opposability import thumb_opposability
from mjhand.names import ACTUATOR_NAMES
from mjhand.paper import PAPER
from mjhand.search.axes import AxisResult
from mjhand.search.axis_space import AxisSpace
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
    _png(out / "renders" / "thumb_axes" / "front.png", (90, 90, 90))
    images["thumb_axes"] = "renders/thumb_axes/front.png"
    _png(out / "renders" / "gestures" / "gallery.png", (120, 60, 160))
    images["gesture_gallery"] = "renders/gestures/gallery.png"
    for obj in ("can", "phone"):
        # Both files are called grasp.png: the report must keep them apart.
        _png(out / "renders" / "grasps" / obj / "grasp.png", (160, 30, 30))
        images["grasps"][obj] = f"renders/grasps/{obj}/grasp.png"
    return images


def _thumb_axes(spec) -> dict:
    """A thumb-axis result shaped by the real :class:`AxisResult`: the spec's own axes
    dominated by candidate 2, the front candidates 1 and 2."""
    space = AxisSpace(30.0)
    candidates = space.candidates(spec, 3, seed=0)

    def score(reached, clinical, pinch, gestures, toi):
        return {
            "reached": reached,
            "clinical": clinical,
            "pinch": pinch,
            "gestures": gestures,
            "toi": toi,
            "card": bool(pinch),
            "pinch_deg": 117.35,
            "positions": [3, 4],
            "gestures_failed": [],
            "seconds": 2.5,
        }

    scores = (score(16, 0, 0, 19, 0.201), score(9, 2, 1, 12, 0.1), score(16, 0, 0, 19, 0.23))
    return AxisResult(
        spec.name, space, tuple(candidates), scores, (1, 2), KapandjiSettings(), 9.5, 3
    ).as_dict()


def _grasps() -> list[dict]:
    held = GraspResult(
        object="can",
        passed=True,
        max_slip_mm=1.2345,
        max_slip_deg=0.87,
        final_slip_mm=0.9,
        contacts=7,
        normal_force_n=12.3456,
        per_chain_force_n={"index": 2.5, "middle": 2.25, "ring": 1.0, "little": 0.5, "thumb": 6.1},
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
        per_chain_force_n={"index": 0.0, "thumb": 0.0},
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
        scene_model, targets=["index_tip", "middle_tip"], thumb_base=spec.thumb.base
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
        "thumb_axes": _thumb_axes(spec),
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


def section_markup(page: str, section: str) -> str:
    """The markup of one section, from its <h2> to the next section."""
    start = page.index(f'<h2 id="{section}">')
    end = page.find("<section>", start)
    return page[start : len(page) if end < 0 else end]
