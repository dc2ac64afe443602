"""Figures of the paper report, re-plotted from the demo's CSVs (``webgear.reports.paper_data.read_csv``
columns). Each returns a matplotlib ``Figure`` (no pyplot state) sized for an A4 page; the
renderer embeds and closes it."""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np
from matplotlib.figure import Figure

Cols = dict[str, list[Any]]
_HALF = ("tab:blue", "tab:red")
MOTIONS = ("period-1", "period-k", "quasi-periodic", "chaotic", "not settled", "diverged", "failed")
"""Order of the motion labels on the motion-map axis (``period-k`` gathers every k > 1)."""


def _f(cols: Cols, key: str) -> np.ndarray:
    return np.asarray(cols[key], float)


def motion_class(label: str) -> str:
    """The motion map's row of a CSV motion label ("period-3" -> "period-k")."""
    if label.startswith("period-") and label != "period-1":
        return "period-k"
    return label if label in MOTIONS else "failed"


def bearing_figure(cols: Cols) -> Figure:
    """Seed Fig. 8: K_xx, K_yy, C_xx, C_yy against speed, one line per sweep of the CSV."""
    fig = Figure(figsize=(6.5, 5.6), constrained_layout=True)
    axes = fig.subplots(2, 2, sharex=True)
    panels = (("Kxx_N_per_m", "$K_{xx}$ (MN/m)", 1e-6), ("Kyy_N_per_m", "$K_{yy}$ (MN/m)", 1e-6),
              ("Cxx_Ns_per_m", "$C_{xx}$ (kN s/m)", 1e-3), ("Cyy_Ns_per_m", "$C_{yy}$ (kN s/m)", 1e-3))
    sweeps = list(dict.fromkeys(cols["sweep"]))
    n = np.asarray(cols["speed_rpm"], float)
    for ax, (key, label, scale) in zip(axes.ravel(), panels):
        for s in sweeps:
            m = np.array([v == s for v in cols["sweep"]])
            load = s.startswith("W=")
            ax.plot(n[m], _f(cols, key)[m] * scale, "k-o" if load else "-", ms=2.5, lw=1.6 if load else 1.1,
                    label=f"fixed load {s[2:]}" if load else f"fixed {s.replace('e=', 'e = ')}")
        ax.set_ylabel(label)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("journal speed (rpm)")
    axes[0, 0].legend(fontsize=7)
    return fig


def materials_figure(configs: Sequence[tuple[str, Cols]], seed_imbalance_percent: dict[str, float]) -> Figure:
    """Seed Fig. 10 / Table 3: DLC of both halves per ring material for each configuration, and
    the imbalance |DLC_1 - DLC_2| / mean beside the seed's (stated in %, drawn as a fraction like
    every imbalance webgear shows)."""
    fig = Figure(figsize=(6.5, 6.4), constrained_layout=True)
    a1, a2 = fig.subplots(2, 1)
    mats = list(dict.fromkeys(m for _, c in configs for m in c["ring_material"]))
    x = np.arange(len(mats))
    w = 0.8 / (len(configs) + 1)
    hatches = ("", "//", "..")
    for j, (name, c) in enumerate(configs):
        row = {m: i for i, m in enumerate(c["ring_material"])}
        for k in range(2):
            y = [c[f"dlc_{k + 1}"][row[m]] if m in row else np.nan for m in mats]
            a1.bar(x + (j - len(configs) / 2) * w + (k - 0.5) * w / 2, y, w / 2, color=_HALF[k],
                   hatch=hatches[j % 3], edgecolor="k", lw=0.4,
                   label=f"{name}: p{k + 1}g{k + 1}")
        imb = [c["imbalance"][row[m]] if m in row else np.nan for m in mats]
        a2.bar(x + (j - len(configs) / 2) * w, imb, w, hatch=hatches[j % 3], edgecolor="k", lw=0.4,
               color=("0.85", "0.6", "0.35")[j % 3], label=f"webgear, {name}")
    seed = [seed_imbalance_percent.get(m, np.nan) / 100 for m in mats]
    a2.bar(x + (len(configs) / 2) * w, seed, w, color="tab:orange", edgecolor="k", lw=0.4, label="seed (Fig. 10)")
    labels = [m.replace("_physical", "\n(physical)").replace("_", " ") for m in mats]
    for ax in (a1, a2):
        ax.set_xticks(x, labels, fontsize=7)
        ax.grid(axis="y", alpha=0.3)
    a1.set_ylabel("DLC = F_max / F_static (-)")
    a1.set_ylim(0.9, None)
    a1.legend(fontsize=6, ncol=2)
    a2.set_ylabel("imbalance |DLC_1 - DLC_2| / mean (fraction)")
    a2.set_xlabel("ring material")
    a2.legend(fontsize=6)
    return fig


def response_figure(series: Sequence[tuple[str, Cols]], param: str, xlabel: str, scale: float = 1.0,
                    log: bool = False) -> Figure:
    """Seed Fig. 11-14 from CSV columns: RMS relative acceleration along both mesh lines against
    ``param`` (top) and the motion label of every point (bottom: the CSV keeps the labels, not
    the Poincare samples of the full bifurcation diagram)."""
    fig = Figure(figsize=(6.5, 6.2), constrained_layout=True)
    a1, a2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": (3, 2)})
    marks = ("o", "s", "^")
    for j, (name, c) in enumerate(series):
        x = _f(c, param) * scale
        for k in range(2):
            a1.plot(x, _f(c, f"rms_acceleration_{k + 1}_m_per_s2"), marker=marks[j % 3], ms=3, lw=0.9,
                    color=_HALF[k], ls="-" if j == 0 else "--", label=f"{name}, mesh line {k + 1}")
        rows = [MOTIONS.index(motion_class(str(m))) + 0.15 * (j - (len(series) - 1) / 2) for m in c["motion"]]
        a2.plot(x, rows, marks[j % 3], ms=4, color=("k", "tab:green", "tab:purple")[j % 3], label=name)
    a1.set_ylabel("RMS relative acceleration (m/s$^2$)")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=7)
    a2.set_yticks(range(len(MOTIONS)), MOTIONS, fontsize=7)
    a2.set_ylim(-0.5, len(MOTIONS) - 0.5)
    a2.invert_yaxis()
    a2.set_ylabel("motion label")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7)
    a2.set_xlabel(xlabel)
    if log:
        a2.set_xscale("log")
    return fig


def dlc_lsc_figure(panels: Sequence[tuple[str, Sequence[tuple[str, Cols]], str, str, float, bool]]) -> Figure:
    """DLC and LSC of both halves against a parameter (seed Fig. 15-20): one row of two axes per
    panel (title, [(name, columns)], param, x label, x scale, log x); a second series in a row
    is drawn dashed."""
    n = len(panels)
    fig = Figure(figsize=(6.5, min(8.0, 2.6 * n + 0.4)), constrained_layout=True)
    axes = np.atleast_2d(fig.subplots(n, 2))
    for row, (title, series, param, xlabel, scale, log) in zip(axes, panels):
        for j, (name, c) in enumerate(series):
            x = _f(c, param) * scale
            for k in range(2):
                for ax, q in zip(row, ("dlc", "lsc")):
                    ax.plot(x, _f(c, f"{q}_{k + 1}"), marker="os"[j % 2], ms=3, lw=0.9, color=_HALF[k],
                            ls="-" if j == 0 else "--", label=f"{name} p{k + 1}g{k + 1}".strip())
        for ax, q in zip(row, ("DLC (-)", "LSC (-)")):
            ax.set_ylabel(q)
            ax.set_xlabel(xlabel)
            ax.set_title(title, fontsize=8)
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="y", useOffset=False)  # DLC/LSC values near 1: show them, not offsets
            if log:
                ax.set_xscale("log")
        row[0].legend(fontsize=6)
    return fig
