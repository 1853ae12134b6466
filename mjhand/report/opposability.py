"""The section "Thumb opposability": the TOI and sigma_r beside the paper's, and each finger's
shared volume as an inline SVG bar chart and a table (template ``report/opposability.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.page import MISSING, Page, is_number

_CHART = {"left": 70, "bar_w": 440, "row_h": 30, "top": 34, "legend_step": 80}
"""The chart's layout [px]: the bars' left edge and full width, a row's height, the first
row's top, the legend's spacing."""


def _toi_chart(p: Page) -> dict[str, Any] | None:
    """Per finger, a bar of v_i stacked by end-effector (v_ij); ``None`` without fingers."""
    fingers = [f for f, _ in p.items("toi", "per_finger_mm3")]
    if not fingers:
        return None
    positions = [q for q, _ in p.items("toi", "volumes_mm3", fingers[0])]
    totals = [p.get("toi", "per_finger_mm3", f) for f in fingers]
    largest = max((t for t in totals if is_number(t)), default=0.0) or 1.0
    left, top, row_h = _CHART["left"], _CHART["top"], _CHART["row_h"]
    legend = [
        (left + j * _CHART["legend_step"], p.name("toi", "volumes_mm3", fingers[0], q, tag="tspan"))
        for j, q in enumerate(positions)
    ]
    bars = []
    for i, finger in enumerate(fingers):
        x, segments = float(left), []
        for q in positions:
            value = p.get("toi", "volumes_mm3", finger, q)
            w = _CHART["bar_w"] * value / largest if is_number(value) and value > 0 else 0.0
            segments.append((x, w))
            x += w
        bars.append(
            {
                "y": top + i * row_h,
                "name": p.name("toi", "per_finger_mm3", finger, tag="tspan"),
                "segments": segments,
                "end": x,
                "total": p.v("toi", "per_finger_mm3", finger, tag="tspan"),
            }
        )
    width, height = left + _CHART["bar_w"] + 130, top + row_h * len(fingers) + 8
    return {
        "left": left,
        "top": top,
        "width": width,
        "height": height,
        "legend": legend,
        "bars": bars,
    }


def opposability_context(p: Page) -> dict[str, Any]:
    """The context of the "Thumb opposability" section."""
    if (stage := p.stage("toi")) is not None:
        return {"stage": stage}
    chart = _toi_chart(p)  # before the table's entries: a malformed part fails as it always did
    volumes = p.items("toi", "volumes_mm3")
    positions = [q for q, _ in volumes[0][1].items()] if volumes else []
    return {
        "stage": None,
        **p.values(
            ("toi",),
            {
                "toi": "toi",
                "rsd_percent": "rsd_percent",
                "thumb_length_mm": "thumb_length_mm",
                "cell_mm": "cell_mm",
                "thumb_samples": "thumb_samples",
                "finger_samples": "finger_samples",
            },
        ),
        "paper_toi": p.v("paper", "toi"),
        "threshold": None
        if p.get("search", "rsd_threshold_percent") is MISSING
        else p.v("search", "rsd_threshold_percent"),
        "balance": None if p.get("checks", "balance") is MISSING else p.v("checks", "balance"),
        "chart": chart,
        "positions": [p.name("toi", "volumes_mm3", volumes[0][0], q) for q in positions],
        "volumes": [
            (
                p.name("toi", "volumes_mm3", f),
                [p.v("toi", "volumes_mm3", f, q) for q in positions],
                p.v("toi", "per_finger_mm3", f),
            )
            for f, _ in volumes
        ],
    }
