"""The search's maps, as PNGs a person looks at (matplotlib, off-screen)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mjhand.io import atomic_path

_STATUS_COLOURS = {
    "rejected": "#d9d9d9",
    "fail": "#e41a1c",
    "not_needed": "#9ecae1",
    "unverified": "#fdae6b",
    "pass": "#4daf4a",
}


def write_plots(result, out_dir: str | Path) -> list[Path]:
    """``toi_xy.png``, ``status.png`` and ``rsd_vs_toi.png`` of a search result."""
    out_dir = Path(out_dir)
    table = np.array([tuple(r.base) for r in result.rows])
    values = tuple(np.unique(table[:, k]) for k in range(4))
    return [
        _save(_toi_map(result, *values), out_dir / "toi_xy.png"),
        _save(_status_map(result, *values), out_dir / "status.png"),
        _save(_balance_plot(result), out_dir / "rsd_vs_toi.png"),
    ]


def _pyplot():
    """matplotlib and its pyplot, off-screen."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return matplotlib, plt


def _save(fig, path: Path) -> Path:
    """Write ``fig`` to ``path`` as a PNG and close it."""
    _, plt = _pyplot()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _index(values: np.ndarray, v: float) -> int:
    """The index of the value of ``values`` nearest ``v``."""
    return int(np.argmin(np.abs(values - v)))


def _toi_map(result, xs, ys, zs, ts):
    """1. TOI over x-y at the best base's z and theta (fails and rejected bases crossed)."""
    _, plt = _pyplot()
    rows, best = result.rows, result.best
    # The slice shown: the best base's z and theta, else the spec-agnostic middle of the space.
    z0 = best.z_mm if best else zs[len(zs) // 2]
    t0 = best.theta_deg if best else ts[len(ts) // 2]
    toi = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        if r.z_mm == z0 and r.theta_deg == t0 and r.toi is not None:
            toi[_index(ys, r.y_mm), _index(xs, r.x_mm)] = r.toi
    fig, ax = plt.subplots(figsize=(6, 4.8))
    image = ax.imshow(toi, origin="lower", extent=_extent(xs, ys), aspect="auto", cmap="viridis")
    fig.colorbar(image, ax=ax, label="TOI")
    for r in rows:
        if r.z_mm == z0 and r.theta_deg == t0 and r.status in ("fail", "rejected"):
            ax.plot(r.x_mm, r.y_mm, "x", color="white" if r.status == "fail" else "#777777", ms=4)
    if best:
        ax.plot(best.x_mm, best.y_mm, "*", color="red", ms=14, label="best base")
        ax.legend(loc="upper right")
    ax.set(
        xlabel="thumb base x [mm]",
        ylabel="thumb base y [mm]",
        title=f"TOI at z = {z0:g} mm, theta = {t0:g} deg (x: fails or rejected)",
    )
    return fig


def _status_map(result, xs, ys, zs, ts):
    """2. Status over the whole space: one x-y panel per theta, each cell the furthest any of
    its z values got (pass > fail > not needed > rejected)."""
    matplotlib, plt = _pyplot()
    rank = {"rejected": 0, "not_needed": 1, "unverified": 2, "fail": 3, "pass": 4}
    names = sorted(rank, key=rank.get)
    cols = min(len(ts), 4)
    lines = int(np.ceil(len(ts) / cols))
    fig, axes = plt.subplots(
        lines, cols, figsize=(3.2 * cols, 3.0 * lines), squeeze=False, sharex=True, sharey=True
    )
    for k, theta in enumerate(ts):
        grid = np.zeros((len(ys), len(xs)))
        for r in result.rows:
            if r.theta_deg == theta:
                i, j = _index(ys, r.y_mm), _index(xs, r.x_mm)
                grid[i, j] = max(grid[i, j], rank[r.status])
        ax = axes[k // cols, k % cols]
        cmap = matplotlib.colors.ListedColormap([_STATUS_COLOURS[n] for n in names])
        ax.imshow(
            grid,
            origin="lower",
            extent=_extent(xs, ys),
            aspect="auto",
            cmap=cmap,
            vmin=-0.5,
            vmax=len(names) - 0.5,
        )
        ax.set_title(f"theta = {theta:g} deg", fontsize=9)
    for k in range(len(ts), lines * cols):
        axes[k // cols, k % cols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("x [mm]")
    for ax in axes[:, 0]:
        ax.set_ylabel("y [mm]")
    handles = [
        matplotlib.patches.Patch(color=_STATUS_COLOURS[n], label=n.replace("_", " ")) for n in names
    ]
    fig.suptitle("Kapandji status over the space (the furthest any z got)")
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.legend(handles=handles, loc="lower center", ncol=len(names), bbox_to_anchor=(0.5, 0.0))
    return fig


def _balance_plot(result):
    """3. sigma_r against TOI, the threshold drawn."""
    _, plt = _pyplot()
    best = result.best
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for status in ("not_needed", "unverified", "fail", "pass"):
        pts = [
            (r.toi, r.rsd_percent) for r in result.rows if r.status == status and r.toi is not None
        ]
        if pts:
            p = np.array(pts)
            ax.plot(p[:, 0], p[:, 1], ".", color=_STATUS_COLOURS[status], ms=3, label=status)
    threshold = result.space.rsd_threshold_percent
    ax.axhline(threshold, color="black", ls="--", lw=1, label=f"threshold {threshold:g} %")
    if best:
        ax.plot(best.toi, best.rsd_percent, "*", color="red", ms=14, label="best base")
    ax.set(xlabel="TOI", ylabel="sigma_r [%]", title="Balance against opposability")
    ax.legend(loc="upper right", fontsize=8)
    return fig


def _extent(xs: np.ndarray, ys: np.ndarray) -> tuple[float, float, float, float]:
    dx = (xs[1] - xs[0]) / 2 if len(xs) > 1 else 0.5
    dy = (ys[1] - ys[0]) / 2 if len(ys) > 1 else 0.5
    return (xs[0] - dx, xs[-1] + dx, ys[0] - dy, ys[-1] + dy)


def write_front(result, path: str | Path) -> Path:
    """The thumb-axis search's front (:class:`mjhand.search.axes.AxisResult`) as a PNG: the
    16-target count against the clinical score, the TOI as colour; every candidate grey,
    the front coloured (a diamond where the lateral pinch holds, the number of gestures that
    pass beside each), the spec's own axes (candidate 0) a star."""
    _, plt = _pyplot()

    path = Path(path)
    started = [k for k, s in enumerate(result.scores) if "note" not in s]
    # A small fixed offset per candidate, so that candidates on one integer cell show apart.
    jitter = np.random.default_rng(0).uniform(-0.18, 0.18, size=(len(result.scores), 2))

    def xy(ks):
        return (
            np.array([result.scores[k]["clinical"] + jitter[k, 0] for k in ks]),
            np.array([result.scores[k]["reached"] + jitter[k, 1] for k in ks]),
        )

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    others = [k for k in started if k not in result.front]
    if others:
        ax.plot(*xy(others), ".", color="#bbbbbb", ms=4, label="dominated")
    front = list(result.front)
    if front:
        # The colour scale spans every candidate's TOI: the front's own spread may be tiny.
        every = [result.scores[k]["toi"] for k in started]
        lo, hi = min(every), max(every)
        points = None
        for marker, pinch, label in (("o", 0, None), ("D", 1, "lateral pinch held")):
            ks = [k for k in front if result.scores[k]["pinch"] == pinch]
            if ks:
                points = ax.scatter(
                    *xy(ks),
                    c=[result.scores[k]["toi"] for k in ks],
                    cmap="viridis",
                    vmin=lo,
                    vmax=hi,
                    marker=marker,
                    s=40,
                    edgecolors="black",
                    lw=0.5,
                    label=label,
                )
        fig.colorbar(
            points, ax=ax, label="TOI (front; the scale spans every candidate)", format="%.3f"
        )
        for k, x, y in zip(front, *xy(front), strict=True):
            ax.annotate(
                f"{result.scores[k]['gestures']}g",
                (x, y),
                xytext=(4, 3),
                textcoords="offset points",
                fontsize=6,
            )
    if 0 in started:
        ax.plot(*xy([0]), "*", mfc="none", mec="red", mew=1.5, ms=17, label="the spec's axes")
    ax.set(
        xlim=(-0.5, 10.5),
        ylim=(-0.5, 16.5),
        xlabel="clinical Kapandji score (0-10)",
        ylabel="16-target test: targets reached",
        title=f"Thumb axes: the front ({len(front)} of {len(result.scores)} candidates; "
        "Ng: gestures passing)",
    )
    ax.legend(loc="lower right", fontsize=8)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
    plt.close(fig)
    return path
