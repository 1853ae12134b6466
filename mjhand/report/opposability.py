"""The section "Thumb opposability": the TOI and sigma_r beside the paper's, and each finger's
shared volume as an inline SVG bar chart and a table."""

from __future__ import annotations

from mjhand.report.markup import note, table
from mjhand.report.page import MISSING, Page, is_number

_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02")


def _toi_chart(p: Page) -> str:
    """Inline SVG: per finger, a bar of v_i stacked by end-effector (v_ij)."""
    fingers = [f for f, _ in p.items("toi", "per_finger_mm3")]
    if not fingers:
        return note("notrun", "No per-finger volumes.")
    positions = [q for q, _ in p.items("toi", "volumes_mm3", fingers[0])]
    totals = [p.get("toi", "per_finger_mm3", f) for f in fingers]
    largest = max((t for t in totals if is_number(t)), default=0.0) or 1.0
    left, bar_w, row_h, top = 70, 440, 30, 34
    width, height = left + bar_w + 130, top + row_h * len(fingers) + 8
    parts = [
        f'<svg class="chart" xmlns="http://www.w3.org/2000/svg" width="{width}" '
        f'height="{height}" viewBox="0 0 {width} {height}" role="img" '
        'aria-label="shared volume per finger">'
    ]
    x = left
    for j, q in enumerate(positions):
        colour = _COLOURS[j % len(_COLOURS)]
        parts.append(f'<rect x="{x}" y="8" width="12" height="12" fill="{colour}"/>')
        parts.append(
            f'<text x="{x + 16}" y="18">{p.name("toi", "volumes_mm3", fingers[0], q, tag="tspan")}'
            "</text>"
        )
        x += 80
    for i, finger in enumerate(fingers):
        y = top + i * row_h
        parts.append(
            f'<text x="{left - 8}" y="{y + 17}" text-anchor="end">'
            f"{p.name('toi', 'per_finger_mm3', finger, tag='tspan')}</text>"
        )
        x = float(left)
        for j, q in enumerate(positions):
            value = p.get("toi", "volumes_mm3", finger, q)
            w = bar_w * value / largest if is_number(value) and value > 0 else 0.0
            parts.append(
                f'<rect x="{x:.1f}" y="{y + 4}" width="{w:.1f}" height="18" '
                f'fill="{_COLOURS[j % len(_COLOURS)]}"/>'
            )
            x += w
        parts.append(
            f'<text x="{x + 6:.1f}" y="{y + 17}">'
            f"{p.v('toi', 'per_finger_mm3', finger, tag='tspan')} mm³</text>"
        )
    parts.append(
        f'<line x1="{left}" y1="{top - 2}" x2="{left}" y2="{height - 4}" stroke="#444"/></svg>'
    )
    return "".join(parts)


def opposability_section(p: Page) -> str:
    """The "Thumb opposability" section."""
    if (stage_note := p.stage("toi", "the opposability index")) is not None:
        return stage_note
    threshold = p.get("search", "rsd_threshold_percent")
    rows = [
        ["TOI", p.v("toi", "toi"), p.v("paper", "toi")],
        [
            "σ<sub>r</sub>, balance of the four fingers [%]",
            p.v("toi", "rsd_percent"),
            ""
            if threshold is MISSING
            else f"search keeps &lt; {p.v('search', 'rsd_threshold_percent')}",
        ],
        ["d<sub>t</sub>, thumb length [mm]", p.v("toi", "thumb_length_mm"), ""],
        ["grid cell [mm]", p.v("toi", "cell_mm"), ""],
        ["samples per thumb DoF", p.v("toi", "thumb_samples"), ""],
        ["samples along each finger", p.v("toi", "finger_samples"), ""],
    ]
    balance = p.get("checks", "balance")
    out = [table(["figure", "this hand", "paper"], rows)]
    if balance is not MISSING:
        out.append(f"<p>Balance check passed: {p.v('checks', 'balance')}.</p>")
    out.append(
        note(
            "info",
            "The paper's TOI is set beside ours for scale only: the paper does not publish its "
            "point clouds, and its d<sub>t</sub> may be measured otherwise. Here d<sub>t</sub> "
            "is the sum of the three thumb link lengths and each cloud is the full ball inside "
            "the structure at the end-effector (see <code>mjhand/metrics/opposability.py</code>).",
        )
    )
    out.append("<h3>Per finger</h3>")
    out.append(
        "<p>Each bar is v<sub>i</sub>, the volume finger i's end-effectors share with the "
        "thumb tip, stacked by end-effector; finger i adds v<sub>i</sub> / d<sub>t</sub>³ to "
        "the TOI, so the bars are to scale with each finger's part of the TOI.</p>"
    )
    out.append(_toi_chart(p))
    volumes = p.items("toi", "volumes_mm3")
    if volumes:
        positions = [q for q, _ in volumes[0][1].items()]
        header = ["finger"] + [
            f"{p.name('toi', 'volumes_mm3', volumes[0][0], q)} [mm³]" for q in positions
        ]
        rows = [
            [p.name("toi", "volumes_mm3", f)]
            + [p.v("toi", "volumes_mm3", f, q) for q in positions]
            + [p.v("toi", "per_finger_mm3", f)]
            for f, _ in volumes
        ]
        out.append(table([*header, "v<sub>i</sub> [mm³]"], rows))
    return "\n".join(out)
