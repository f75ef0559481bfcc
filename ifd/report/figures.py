"""Report figures: matplotlib (Agg, no display), each saved as PNG and SVG beside the page.

Every function takes plain arrays (the same numbers that go to ``data/*.csv``) and a path stem
``.../figures/<id>``; it writes ``<id>.png`` and ``<id>.svg`` and returns the relative file names.
SVG output is made reproducible (fixed hash salt, no date) so that re-running a report gives the same bytes.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

_READY = False


def _plt():
    global _READY
    import matplotlib

    if not _READY:
        matplotlib.use("Agg", force=True)
        matplotlib.rcParams.update({
            "svg.hashsalt": "ifd-report", "figure.dpi": 100, "savefig.dpi": 110, "font.size": 9,
            "axes.grid": True, "grid.alpha": 0.3, "axes.spines.top": False, "axes.spines.right": False,
            "legend.fontsize": 8, "legend.frameon": False,
        })
        _READY = True
    import matplotlib.pyplot as plt

    return plt


def save(fig, stem: Path) -> dict:
    plt = _plt()
    stem.parent.mkdir(parents=True, exist_ok=True)
    # The layout is fixed by tight_layout in each figure function: no bbox_inches="tight" (it costs one more
    # full draw per file).
    fig.savefig(stem.with_suffix(".png"), metadata={"Software": None})
    fig.savefig(stem.with_suffix(".svg"), metadata={"Date": None, "Creator": None})
    plt.close(fig)
    rel = stem.parent.name
    return {"png": f"{rel}/{stem.name}.png", "svg": f"{rel}/{stem.name}.svg"}


def sweep_figure(stem: Path, tension, series: dict, highlight: float | None, xlabel="tether tension F_ext [N]") -> dict:
    """A 2x2 grid of panels over the swept tension; ``series`` maps panel title -> {label: y array}."""
    plt = _plt()
    n = len(series)
    cols = 2
    rows = (n + 1) // 2
    fig, axes = plt.subplots(rows, cols, figsize=(9.0, 3.0 * rows), squeeze=False)
    for ax, (title, lines) in zip(axes.flat, series.items()):
        for label, y in lines.items():
            style = "--" if "Cardano" in label or "classical" in label else "-"
            ax.plot(tension, y, style, marker="o", ms=3.5, label=label)
        if highlight is not None:
            ax.axvline(highlight, color="0.35", lw=0.9, ls=":")
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.legend()
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    if highlight is not None:
        fig.suptitle(f"dotted line: zero-bank tension {highlight:.4g} N (eq. 43)", fontsize=9)
    fig.tight_layout()
    return save(fig, stem)


def residual_figure(stem: Path, phase_deg, curves: dict, tolerance: float | None) -> dict:
    """Log-scale residuals against phase; ``curves`` maps label -> array (relative, >= 0)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9.0, 3.6))
    for label, y in curves.items():
        y = np.abs(np.asarray(y, dtype=float))
        # exact zeros cannot be drawn on a log axis: they are shown at 1e-18 (the CSV keeps the true value)
        ax.semilogy(phase_deg, np.maximum(y, 1e-18), marker=".", label=label)
    if tolerance:
        ax.axhline(tolerance, color="crimson", lw=1.0, ls="--", label=f"tolerance {tolerance:g}")
    ax.set_xlabel("phase psi along the circle [deg]")
    ax.set_ylabel("|residual|")
    ax.set_title("forces / (m g), moments / (q S b)", fontsize=9, loc="left")
    ax.legend(ncol=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=7.5)
    fig.tight_layout()
    return save(fig, stem)


def timeseries_figure(stem: Path, panels: dict) -> dict:
    """Stacked panels over time; ``panels`` maps title -> {label: (t, y)}."""
    plt = _plt()
    n = len(panels)
    fig, axes = plt.subplots(n, 1, figsize=(9.0, 1.7 * n + 0.8), sharex=True, squeeze=False)
    handles = labels = None
    for ax, (title, lines) in zip(axes[:, 0], panels.items()):
        for label, (t, y) in lines.items():
            ax.plot(t, y, lw=1.0, label=label)
        ax.set_title(title, fontsize=8.5, loc="left")
        handles, labels = ax.get_legend_handles_labels()
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    if handles:
        fig.legend(handles, labels, loc="upper right", ncol=len(labels), fontsize=8.5)
    return save(fig, stem)


def xy_figure(stem: Path, panels: dict, xlabel: str) -> dict:
    """Side-by-side panels; ``panels`` maps title -> {label: (x, y)}."""
    plt = _plt()
    n = len(panels)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n, 3.4), squeeze=False)
    for ax, (title, lines) in zip(axes[0], panels.items()):
        for label, (x, y) in lines.items():
            style = "--" if "classical" in label else "-"
            ax.plot(x, y, style, marker="o", ms=3.5, label=label)
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.legend()
    fig.tight_layout()
    return save(fig, stem)
