"""The search's outputs: ``candidates.csv``, ``best.json`` and the maps, and the top table a
person reads on the terminal."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from mjhand.io import atomic_path
from mjhand.search.plots import write_plots
from mjhand.search.results import SearchResult

CSV_COLUMNS = (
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
    "checked",
    "screen_mm",
    "note",
)


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def write_search(result: SearchResult, out_dir: str | Path) -> list[Path]:
    """Write ``candidates.csv``, ``best.json`` and the plots into ``out_dir``, atomically."""
    out_dir = Path(out_dir)
    with atomic_path(out_dir / "candidates.csv") as tmp:
        with tmp.open("w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(CSV_COLUMNS)
            for row in result.rows:
                writer.writerow([_cell(getattr(row, c)) for c in CSV_COLUMNS])
    with atomic_path(out_dir / "best.json") as tmp:
        tmp.write_text(json.dumps(result.as_dict(), indent=2) + "\n", encoding="utf-8")
    return [out_dir / "candidates.csv", out_dir / "best.json", *write_plots(result, out_dir)]


def top_table(result: SearchResult) -> str:
    """The ranking a person reads, with the counts per status."""
    counts = result.counts()
    lines = [
        f"{len(result.rows)} candidates ({'exact' if result.exact else 'fast'}, "
        f"{result.seconds:.1f} s): "
        + ", ".join(f"{n} {s.replace('_', ' ')}" for s, n in counts.items()),
    ]
    best = result.best
    threshold = result.space.rsd_threshold_percent
    if not result.complete:
        lines.append(
            f"incomplete: {result.stopped or 'the budget of verifications ran out'}; "
            f"{counts['unverified']} bases that could change the answer were not verified"
        )
    if best is None:
        verified = "verified " if not result.complete else ""
        lines.append(f"no {verified}base passes the Kapandji test with sigma_r < {threshold:g} %")
        lines += failure_lines(result)
        return "\n".join(lines)
    lines.append(
        f"best base: ({best.x_mm:g}, {best.y_mm:g}, {best.z_mm:g}) mm, {best.theta_deg:g} deg: "
        f"TOI {best.toi:.4f}, sigma_r {best.rsd_percent:.1f} %"
    )
    header = ("rank", "x mm", "y mm", "z mm", "theta", "TOI", "sigma_r %")
    lines.append(" ".join(f"{h:>9s}" for h in header))
    for k, r in enumerate(result.ranking, 1):
        cells = (str(k), *(f"{v:g}" for v in r.base), f"{r.toi:.4f}", f"{r.rsd_percent:.1f}")
        lines.append(" ".join(f"{c:>9s}" for c in cells))
    return "\n".join(lines)


def failure_lines(result: SearchResult, most: int = 4) -> list[str]:
    """Why no base passed, a person's lines: the targets that failed, how often, how close,
    against what, and what to change (:meth:`SearchResult.advice`)."""
    lines = []
    for f in result.failures[:most]:
        pairs = "; ".join(f"{' / '.join(p['pair'])} ({p['bases']})" for p in f["closest_pairs"][:2])
        lines.append(
            f"  {f['target']} failed first on {f['bases']} bases, closest {f['min_error_mm']:g} "
            f"mm; closest pair: {pairs or 'none'}"
        )
    lines += [f"  to change: {a}" for a in result.advice()]
    return lines
