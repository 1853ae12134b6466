"""The search's outputs: candidates.csv, best.json and the maps, nothing else left behind."""

import csv
import json

from mjhand.search import write_search


def test_outputs(tmp_path, pads_search):
    paths = write_search(pads_search, tmp_path)
    assert {p.name for p in paths} == {
        "candidates.csv",
        "best.json",
        "toi_xy.png",
        "status.png",
        "rsd_vs_toi.png",
    }
    with (tmp_path / "candidates.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(pads_search.rows)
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
    assert best["best"]["x_mm"] == pads_search.best.x_mm
    assert best["statuses"] == pads_search.counts()
    assert not list(tmp_path.glob(".*"))
