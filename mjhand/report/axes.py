"""The section "Thumb axes": the thumb-axis search's front (:mod:`mjhand.search.axes`), where
the spec's own axes sit against it, and the plot of the front."""

from __future__ import annotations

from mjhand.report.markup import note
from mjhand.report.page import MISSING, Column, Key, Page


def _axes(p: Page, record: Key) -> str:
    return "<br>".join(
        f"{name}: {p.v(*record, name, 'azimuth_deg')} / {p.v(*record, name, 'elevation_deg')}"
        for name in ("cmc_abd", "cmc_flex", "mcp")
    )


_COLUMNS: tuple[Column, ...] = (
    ("k", "k"),
    ("targets reached", "reached"),
    ("clinical score", "clinical"),
    ("lateral pinch", "pinch"),
    ("gestures passing", "gestures"),
    ("TOI", "toi"),
    ("card held", "card"),
    ("pad from facing the index [deg]", "pinch_deg"),
    ("CMC order", "cmc_order"),
    ("pulp [deg]", "pulp_deg"),
    ("axes azimuth / elevation [deg]", _axes),
)


def axes_section(p: Page) -> str:
    """The "Thumb axes" section."""
    what = "the thumb-axis search (mjhand design --thumb-axes N, or mjhand thumb-axes)"
    if (stage_note := p.stage("thumb_axes", what)) is not None:
        return stage_note
    a = ("thumb_axes",)
    out = [
        f"<p>{p.v(*a, 'candidates')} sets of thumb axes, CMC orders and pulp angles in "
        f"{p.v(*a, 'rounds')} round(s) around the spec's (each angle within "
        f"{p.v(*a, 'space', 'spread_deg')} deg; seed {p.v(*a, 'seed')}), each scored by the "
        "real tests at the chosen base: the Kapandji test, the card's lateral pinch (held, "
        f"with the pad within {p.v(*a, 'pinch_cone_deg')} deg of facing the index), the "
        f"gesture library and the TOI; {p.v(*a, 'seconds')} s. The front: the sets no other "
        "beats on every one of these.</p>",
        p.record_table((*a, "front"), _COLUMNS),
    ]
    ref = (*a, "reference")
    if p.get(*ref, "note") is not MISSING:
        out.append(note("info", f"The spec's own axes: {p.v(*ref, 'note')}."))
    elif p.get(*ref, "on_front") is True:
        out.append(note("info", f"The spec's own axes (k {p.v(*ref, 'k')}) are on the front."))
    else:
        count = p.length(*ref, "dominated_by")
        over = ", ".join(p.v(*ref, "dominated_by", i, "k") for i in range(count))
        out.append(
            note(
                "info",
                f"The spec's own axes (k {p.v(*ref, 'k')}: {p.v(*ref, 'reached')} targets "
                f"reached, clinical score {p.v(*ref, 'clinical')}, {p.v(*ref, 'gestures')} "
                "gestures passing, TOI "
                f"{p.v(*ref, 'toi')}) are dominated, e.g. by k {over}.",
            )
        )
    chosen = (*a, "chosen")
    if isinstance(p.get(*chosen), dict):
        met = [
            f"{label} {p.v(*chosen, 'goal', key)}"
            for key, label in (
                ("targets", "all targets"),
                ("clinical", "the whole clinical score"),
                ("pinch", "the lateral pinch"),
                ("gestures", "every gesture"),
            )
        ]
        out.append(
            note(
                "info",
                f"Chosen: k {p.v(*chosen, 'k')}, the front's best taking the targets first, then "
                "the clinical score, the pinch, the gestures and the TOI. Goals met: "
                + "; ".join(met)
                + ".",
            )
        )
    caption = "the front: the targets reached against the clinical score"
    out.append(p.figure(caption, "images", "thumb_axes"))
    return "\n".join(out)
