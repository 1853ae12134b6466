"""The thumb-axis search's files (:mod:`mjhand.search.axes`): every candidate and the front as
CSV, the front as JSON and as a plot, and the table a person reads."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from mjhand.io import atomic_path
from mjhand.search.axes import AxisResult
from mjhand.search.axis_space import AXES

CSV_COLUMNS = (
    "k",
    "on_front",
    "reached",
    "clinical",
    "pinch",
    "gestures",
    "toi",
    "rsd_percent",
    "card",
    "pad_faces",
    "pinch_deg",
    "position1_mm",
    "positions",
    "gestures_failed",
    "card_failure",
    "cmc_order",
    "cmc_abd_az",
    "cmc_abd_el",
    "cmc_flex_az",
    "cmc_flex_el",
    "mcp_az",
    "mcp_el",
    "pulp_deg",
    "seconds",
    "toi_seconds",
    "note",
)


def _cells(result: AxisResult, k: int) -> list[str]:
    score, c = result.scores[k], result.candidates[k]
    values = {
        "k": k,
        "on_front": k in result.front,
        **score,
        "positions": " ".join(map(str, score.get("positions", []))),
        "gestures_failed": " ".join(score.get("gestures_failed", [])),
        "pulp_deg": c.pulp_deg,
        "cmc_order": c.cmc_order,
    }
    for name in AXES:
        values[f"{name}_az"], values[f"{name}_el"] = getattr(c, name)
    out = []
    for column in CSV_COLUMNS:
        value = values.get(column)
        if isinstance(value, bool):
            out.append("true" if value else "false")
        elif isinstance(value, float):
            out.append(f"{value:.6g}")
        else:
            out.append("" if value is None else str(value))
    return out


def write_axes(result: AxisResult, out_dir: str | Path) -> list[Path]:
    """``candidates.csv`` (every candidate), ``front.csv``, ``front.json`` and ``front.png``
    into ``out_dir``, each written atomically."""
    from mjhand.search.plots import write_front

    out_dir = Path(out_dir)
    paths = []
    for name, ks in (("candidates.csv", range(len(result.scores))), ("front.csv", result.front)):
        with atomic_path(out_dir / name) as tmp:
            with tmp.open("w", newline="", encoding="utf-8") as f:
                writer = csv.writer(f)
                writer.writerow(CSV_COLUMNS)
                writer.writerows(_cells(result, k) for k in ks)
        paths.append(out_dir / name)
    with atomic_path(out_dir / "front.json") as tmp:
        tmp.write_text(json.dumps(result.as_dict(), indent=2) + "\n", encoding="utf-8")
    paths.append(out_dir / "front.json")
    paths.append(write_front(result, out_dir / "front.png"))
    return paths


def front_table(result: AxisResult) -> str:
    """The front a person reads, best 16-target count first, and where the spec's axes sit."""
    lines = [
        f"{len(result.scores)} candidates in {result.rounds} round(s) "
        f"({result.computed} scored now, {result.seconds:.1f} s); the front: {len(result.front)}",
        f"{'k':>5s} {'16':>3s} {'clin':>4s} {'pinch':>5s} {'gest':>4s} {'TOI':>7s} "
        f"{'pad deg':>7s}  axes az/el deg, pulp, CMC order",
    ]
    for k in sorted(result.front, key=lambda k: tuple(-v for v in result.objectives(k))):
        lines.append(_line(result, k))
    ref = result.reference
    if "note" in ref:
        lines.append(f"the spec's axes (k 0): {ref['note']}")
    else:
        where = "on the front" if ref["on_front"] else "dominated"
        lines.append(f"the spec's axes (k 0), {where}:")
        lines.append(_line(result, 0))
        if ref.get("dominated_by"):
            lines.append("dominated by, e.g.:")
            lines.extend(_line(result, d["k"]) for d in ref["dominated_by"][:3])
    if result.chosen is not None:
        goal = result.goal(result.chosen)
        missed = [name for name in ("targets", "clinical", "pinch", "gestures") if not goal[name]]
        lines.append(
            "chosen (the most targets, then clinical, pinch, gestures, TOI): "
            + ("every goal met" if not missed else f"misses the goal on {', '.join(missed)}")
        )
        lines.append(_line(result, result.chosen))
    return "\n".join(lines)


def _line(result: AxisResult, k: int) -> str:
    s, c = result.scores[k], result.candidates[k]
    axes = " ".join(f"{a:.0f}/{e:.0f}" for a, e in (c.cmc_abd, c.cmc_flex, c.mcp))
    return (
        f"{k:5d} {s['reached']:3d} {s['clinical']:4d} {s['pinch']:5d} {s['gestures']:4d} "
        f"{s['toi']:7.4f} {s['pinch_deg']:7.1f}  {axes}, {c.pulp_deg:.0f}, {c.cmc_order}"
    )
