"""Hands side by side: the same tests on each (``mjhand compare --hand A --hand B``).

For each hand (a description, :mod:`mjhand.hand`): the 16-target Kapandji test and the
clinical score (:mod:`mjhand.metrics.kapandji`), the TOI and sigma_r
(:func:`mjhand.metrics.opposability.model_opposability`), the per-finger volumes, and the
hand's length and breadth (:meth:`mjhand.hand.preparation.PreparedHand.sizes_mm`). Written as
``compare.json`` and ``compare.md`` (one column per hand), and per hand its Kapandji renders
and contact sheet (``<hand>/contact_sheet.png``), its ``kapandji.json`` and ``toi.json``.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

from mjhand.escape import markdown_text
from mjhand.hand.preparation import PreparedHand, prepared
from mjhand.io import atomic_path, output_errors
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.names import FINGERS, POSITIONS


@dataclass(frozen=True)
class HandFigures:
    name: str
    kapandji: dict
    toi: dict
    sizes_mm: dict
    seconds: dict

    def as_dict(self) -> dict:
        k, t = self.kapandji, self.toi
        return {
            "hand": self.name,
            "reached": k["reached"],
            "targets": {
                f"{r['finger']}_{r['position']}": {
                    "reached": r["reached"],
                    "error_mm": r["error_mm"],
                    "min_distance_mm": r["min_distance_mm"],
                }
                for r in k["targets"]
            },
            "kapandji_score": k["kapandji_score"],
            "toi": t["toi"],
            "sigma_r_percent": t["rsd_percent"],
            "per_finger_mm3": t["per_finger_mm3"],
            "thumb_length_mm": t["thumb_length_mm"],
            "length_mm": round(self.sizes_mm["length_mm"], 2),
            "breadth_mm": round(self.sizes_mm["breadth_mm"], 2),
            "seconds": {k: round(v, 1) for k, v in self.seconds.items()},
        }


def measure_hand(
    hand: PreparedHand,
    *,
    settings: KapandjiSettings | None = None,
    cell_mm: float = 2.0,
    render_dir: Path | None = None,
):
    """The figures of one prepared hand; renders its Kapandji poses into ``render_dir``."""
    from mjhand.metrics.kapandji import render_kapandji, run_kapandji
    from mjhand.metrics.opposability import model_opposability

    began = time.perf_counter()
    result = run_kapandji(hand.model, settings=settings)
    kapandji_s = time.perf_counter() - began
    began = time.perf_counter()
    toi = model_opposability(hand.model, cell_mm=cell_mm)
    toi_s = time.perf_counter() - began
    if render_dir is not None:
        render_kapandji(hand.model, result, render_dir)
    figures = HandFigures(
        hand.name,
        result.as_dict(),
        toi.as_dict(),
        hand.sizes_mm(),
        {"kapandji": kapandji_s, "toi": toi_s},
    )
    return figures, result


def compare_hands(
    names: list[str],
    out: str | Path | None = None,
    *,
    settings: KapandjiSettings | None = None,
) -> list[HandFigures]:
    """Measure each hand; with ``out``, write the table, the JSON and the contact sheets."""
    out = Path(out) if out is not None else None
    settings = settings or KapandjiSettings()
    hands = [prepared(n) for n in names]
    seen = set()
    for hand in hands:
        if hand.name in seen:
            from mjhand.errors import HandError

            raise HandError(f"--hand {hand.name}: given twice; accepted: distinct hands")
        seen.add(hand.name)
    figures = []
    for hand in hands:
        where = None if out is None else out / hand.name
        fig, _ = measure_hand(hand, settings=settings, render_dir=where)
        figures.append(fig)
        if where is not None:
            _write(where / "kapandji.json", json.dumps(fig.kapandji, indent=2) + "\n")
            _write(where / "toi.json", json.dumps(fig.toi, indent=2) + "\n")
    if out is not None:
        table = {
            "hands": [f.as_dict() for f in figures],
            "tol_mm": settings.tol_mm,
            "eps_mm": settings.eps_mm,
        }
        _write(out / "compare.json", json.dumps(table, indent=2) + "\n")
        _write(out / "compare.md", markdown(figures))
    return figures


def _write(path: Path, text: str) -> None:
    with output_errors(path):
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as tmp:
            tmp.write_text(text, encoding="utf-8")


def markdown(figures: list[HandFigures]) -> str:
    """The side-by-side table: one column per hand."""
    rows = [f.as_dict() for f in figures]
    head = "| | " + " | ".join(markdown_text(r["hand"]) for r in rows) + " |"
    lines = [head, "|---|" + "---:|" * len(rows)]

    def row(label, cells):
        lines.append(f"| {label} | " + " | ".join(cells) + " |")

    row("16-target Kapandji test", [f"{r['reached']}/16" for r in rows])
    row("clinical Kapandji score", [f"{r['kapandji_score']}/10" for r in rows])
    row("TOI", [f"{r['toi']:.4f}" for r in rows])
    row("sigma_r [%]", [f"{r['sigma_r_percent']:.1f}" for r in rows])
    for finger in FINGERS:
        row(f"{finger} volume [mm^3]", [f"{r['per_finger_mm3'][finger]:.0f}" for r in rows])
    row("thumb length [mm]", [f"{r['thumb_length_mm']:.1f}" for r in rows])
    row("hand length [mm]", [f"{r['length_mm']:.1f}" for r in rows])
    row("hand breadth [mm]", [f"{r['breadth_mm']:.1f}" for r in rows])
    for finger in FINGERS:
        for p in POSITIONS:
            cells = []
            for r in rows:
                t = r["targets"][f"{finger}_{p}"]
                cells.append(f"{'yes' if t['reached'] else 'NO'} ({t['error_mm']:.2f} mm)")
            row(f"{finger} {p}", cells)
    row(
        "Kapandji / TOI time [s]",
        [f"{r['seconds']['kapandji']} / {r['seconds']['toi']}" for r in rows],
    )
    lines.append("")
    lines.append(
        "A target is reached when the pulp is within the tolerance of it with no geom pair "
        "deeper than eps; contact sheets: `<hand>/contact_sheet.png`."
    )
    return "\n".join(lines) + "\n"
