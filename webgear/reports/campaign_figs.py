"""Figures of the campaign report's data and surrogate sections (matplotlib ``Figure`` objects,
no pyplot state): coverage of the search box, parity and residuals from a surrogate's quality
record, calibration, learning curve, confusion matrix, and the campaign's verified points.

Every function takes plain records (dicts, arrays, DataFrames) and returns a ``Figure`` sized for
an A4 page (at most 6.5 x 8 inches). Dense point clouds are rasterized inside the SVG (an inline
PNG image; axes, text and lines stay vector): a few hundred kB less per figure."""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

UNITS = {"dlc": "-", "lsc": "-", "imbalance": "fraction", "mean_load_imbalance": "fraction",
         "rms_acceleration": "m/s^2", "contact_loss_fraction": "-", "spline_engagement_fraction": "-",
         "thrust_film_min_ratio": "-"}


def unit_of(output: str) -> str:
    """The unit of a response output name (its stem before _1/_2)."""
    for stem, unit in UNITS.items():
        if output.startswith(stem):
            return unit
    return "-"


def _grid(n: int, cols: int = 4, w: float = 6.5, h_row: float = 1.55) -> tuple[Figure, np.ndarray]:
    rows = max(1, math.ceil(n / cols))
    fig = Figure(figsize=(w, min(8.0, 0.5 + h_row * rows)), constrained_layout=True)
    axes = np.atleast_1d(fig.subplots(rows, cols)).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes


def coverage(unit_points: Mapping[str, np.ndarray], names: Sequence[str]) -> Figure:
    """Each searched variable (a row) with every point's position in its range (0 = low bound,
    1 = high bound; a categorical variable by level index), one colour per point set."""
    fig = Figure(figsize=(6.5, min(8.0, 0.9 + 0.32 * len(names))), constrained_layout=True)
    ax = fig.subplots()
    palette = ("0.6", "tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink",
               "tab:olive", "tab:cyan")
    colours = [palette[i % len(palette)] for i in range(len(unit_points))]   # every point set, however many
    offsets = np.linspace(-0.25, 0.25, max(len(unit_points), 1))
    for (label, u), c, off in zip(unit_points.items(), colours, offsets):
        if len(u) == 0:
            continue
        for j in range(len(names)):
            ax.plot(u[:, j], np.full(len(u), j + off), "|", color=c, ms=5, alpha=0.6, rasterized=len(u) > 50,
                    label=f"{label} ({len(u)})" if j == 0 else None)
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(-0.02, 1.02)
    ax.set_xlabel("position in the search range (0 = lower bound, 1 = upper bound) (-)")
    ax.grid(alpha=0.3, axis="x")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3)
    return fig


def parity(parity_rec: Mapping[str, Mapping[str, Sequence[float]]]) -> Figure:
    """Predicted against full-model value for each output (held-out points), with the y = x line."""
    outs = list(parity_rec)
    fig, axes = _grid(len(outs))
    for ax, c in zip(axes, outs):
        t, p = np.asarray(parity_rec[c]["truth"], float), np.asarray(parity_rec[c]["pred"], float)
        ax.plot(t, p, ".", ms=2, color="tab:blue", alpha=0.6, label="held-out point", rasterized=True)
        lo, hi = _span(t, p)
        ax.plot([lo, hi], [lo, hi], "k-", lw=0.7, label="y = x")
        ax.set_title(c, fontsize=6.5)
        ax.tick_params(labelsize=5.5)
        ax.set_xlabel(f"full model ({unit_of(c)})", fontsize=6)
        ax.set_ylabel(f"surrogate ({unit_of(c)})", fontsize=6)
    axes[0].legend(fontsize=5.5, loc="upper left")
    return fig


def _span(*arrays: np.ndarray) -> tuple[float, float]:
    a = np.concatenate([np.asarray(x, float).ravel() for x in arrays])
    a = a[np.isfinite(a)]
    if not a.size:
        return 0.0, 1.0
    lo, hi = float(a.min()), float(a.max())
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi), 1e-12) * 0.05
    return lo - pad, hi + pad


def residuals(parity_rec: Mapping[str, Mapping[str, Sequence[float]]]) -> Figure:
    """Histogram of the standardised residual (prediction - full model) / predicted std per output,
    with the standard normal density a calibrated surrogate follows."""
    outs = list(parity_rec)
    fig, axes = _grid(len(outs))
    z_axis = np.linspace(-4, 4, 200)
    for ax, c in zip(axes, outs):
        r = parity_rec[c]
        t, p, s = (np.asarray(r[k], float) for k in ("truth", "pred", "std"))
        z = (p - t) / np.maximum(s, 1e-300)
        z = z[np.isfinite(z)]
        ax.hist(np.clip(z, -4, 4), bins=24, range=(-4, 4), density=True, color="tab:blue", alpha=0.6,
                label="held-out points")
        ax.plot(z_axis, np.exp(-z_axis ** 2 / 2) / math.sqrt(2 * math.pi), "k-", lw=0.7, label="N(0, 1)")
        ax.set_title(c, fontsize=6.5)
        ax.tick_params(labelsize=5.5)
        ax.set_xlabel("(pred - truth) / std (-)", fontsize=6)
        ax.set_ylabel("density (-)", fontsize=6)
    axes[0].legend(fontsize=5.5, loc="upper left")
    return fig


def calibration_and_learning(quality: Mapping[str, Any]) -> Figure:
    """Coverage against the nominal level (left) and the learning curve's headline errors (right)."""
    fig = Figure(figsize=(6.5, 2.8), constrained_layout=True)
    a1, a2 = fig.subplots(1, 2)
    curve = (quality.get("calibration") or {}).get("curve")
    if curve:
        a1.plot(curve["nominal"], curve["observed"], "o-", color="tab:blue", ms=3, label="observed (all outputs)")
    a1.plot([0, 1], [0, 1], "k-", lw=0.7, label="perfect calibration")
    a1.set_xlabel("nominal coverage of the predicted interval (-)")
    a1.set_ylabel("observed coverage (-)")
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3)
    lc = quality.get("learning_curve") or []
    if lc:
        n = [row["n_train"] for row in lc]
        for key in ("imbalance_abs_p95", "dlc_rel_p95", "lsc_rel_p95", "rms_acceleration_rel_p95"):
            a2.loglog(n, [row["headline"].get(key) or np.nan for row in lc], "o-", ms=3, label=key)
        a2.legend(fontsize=6)
    a2.set_xlabel("training points (-)")
    a2.set_ylabel("95th-percentile error (-)")
    a2.set_title("learning curve (held-out set)", fontsize=8)
    a2.grid(alpha=0.3, which="both")
    return fig


def confusion(classifier: Mapping[str, Any]) -> Figure:
    """The classifier's confusion matrix on the held-out set (counts; rows: full model)."""
    conf = np.asarray(classifier["confusion"], float)
    classes = list(classifier["classes"])
    fig = Figure(figsize=(3.6, 3.0), constrained_layout=True)
    ax = fig.subplots()
    im = ax.imshow(np.log10(conf + 1), cmap="Blues")
    for i in range(conf.shape[0]):
        for j in range(conf.shape[1]):
            ax.text(j, i, f"{int(conf[i, j])}", ha="center", va="center", fontsize=8,
                    color="white" if conf[i, j] > conf.max() / 3 else "black")
    ax.set_xticks(range(len(classes)), classes, fontsize=7)
    ax.set_yticks(range(len(classes)), classes, fontsize=7)
    ax.set_xlabel("predicted class")
    ax.set_ylabel("full-model class")
    fig.colorbar(im, ax=ax, label="log10(count + 1) (-)", shrink=0.8)
    return fig


def verified_parity(rows: Sequence[Mapping[str, Any]], outputs: Sequence[str]) -> Figure:
    """The campaign's own verified (candidate, scenario) points: surrogate prediction +- 2 std
    against the full model with Reynolds bearings, one panel per output, one colour per source."""
    fig, axes = _grid(len(outputs))
    sources = sorted({str(r["source"]) for r in rows})
    # a campaign that spends its budget has many rounds: the palette repeats rather than running out
    palette = ("tab:gray", "tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink",
               "tab:olive", "tab:cyan")
    colours = {src: palette[i % len(palette)] for i, src in enumerate(sources)}
    for ax, c in zip(axes, outputs):
        vs, ps = [], []
        for src in sources:
            sel = [r for r in rows if r["source"] == src and r.get(f"verified.{c}") is not None]
            v = np.array([_f(r.get(f"verified.{c}")) for r in sel])
            p = np.array([_f(r.get(f"predicted.{c}")) for r in sel])
            s = np.array([_f(r.get(f"predicted_std.{c}")) for r in sel])
            if not len(v):
                continue
            ax.errorbar(v, p, yerr=2 * np.nan_to_num(s), fmt="o", ms=2.5, lw=0.6, color=colours[src],
                        label=src if c == outputs[0] else None)
            vs.append(v)
            ps.append(p)
        if vs:
            lo, hi = _span(*vs, *ps)
            ax.plot([lo, hi], [lo, hi], "k-", lw=0.7)
        ax.set_title(c, fontsize=6.5)
        ax.tick_params(labelsize=5.5)
        ax.set_xlabel(f"full model ({unit_of(c)})", fontsize=6)
        ax.set_ylabel(f"surrogate +- 2 std ({unit_of(c)})", fontsize=6)
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, fontsize=6, loc="outside lower center", ncol=3)
    return fig


def _f(x: Any) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return float("nan")
    return v
