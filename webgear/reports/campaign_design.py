"""The recommended design beside the baseline, drawn from the stored design record
(``webgear.optimize.report_records.DesignRecord``, computed by ``webgear.optimize.report_data``):
the DLC time histories and mesh-force spectra of one full-model run each (Reynolds bearings, the
model's defaults), and the speed sweep around the operating point with the motion labels."""

from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.figure import Figure

from webgear.optimize.report_records import DesignSeries, SpeedSweep

_C = ("tab:blue", "tab:red")


def _a(xs: Sequence[float | None]) -> np.ndarray:
    return np.array([np.nan if x is None else x for x in xs], float)


def histories(series: Sequence[DesignSeries]) -> Figure:
    """DLC time histories F_i(t) / F_static of both halves, one column per design."""
    fig = Figure(figsize=(6.5, 2.6), constrained_layout=True)
    axes = np.atleast_1d(fig.subplots(1, len(series), sharey=True))
    for ax, s in zip(axes, series):
        for k, c in enumerate(_C):
            dlc = "-" if s.dlc[k] is None else f"{s.dlc[k]:.3f}"
            ax.plot(_a(s.time_ms), _a(s.force_ratio[k]), color=c, lw=0.6, label=f"half {k + 1}: DLC {dlc}")
        ax.set_title(f"{s.name} ({s.motion})", fontsize=8)
        ax.set_xlabel("time in the window (ms)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper right")
    axes[0].set_ylabel("mesh force / static force (-)", fontsize=7)
    return fig


def spectra(series: Sequence[DesignSeries]) -> Figure:
    """Mesh-force amplitude spectra of both halves, one column per design."""
    fig = Figure(figsize=(6.5, 2.5), constrained_layout=True)
    axes = np.atleast_1d(fig.subplots(1, len(series), sharey=True))
    for ax, s in zip(axes, series):
        f = _a(s.frequency_kHz)
        for k, c in enumerate(_C):
            ax.semilogy(f, _a(s.amplitude_N[k]) + 1e-6, color=c, lw=0.6, label=f"half {k + 1}")
        ax.set_title(s.name, fontsize=8)
        ax.set_xlabel("frequency (kHz)", fontsize=7)
        ax.set_xlim(0, float(np.nanmax(f)) if len(f) else 1.0)
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    axes[0].set_ylabel("mesh force amplitude (N)", fontsize=7)
    return fig


def sweep_figure(sweeps: Sequence[SpeedSweep], n0: float) -> Figure:
    """DLC of both halves and imbalance against speed, the motion label at each point, one column
    per design (shared axes)."""
    fig = Figure(figsize=(6.5, 4.4), constrained_layout=True)
    axes = fig.subplots(2, len(sweeps), sharex=True, sharey="row", squeeze=False)
    for j, sr in enumerate(sweeps):
        x = _a(sr.speeds_rpm)
        dlc = np.column_stack([_a(d) for d in sr.dlc]) if len(x) else np.zeros((0, 2))
        a1, a2 = axes[0, j], axes[1, j]
        for k, c in enumerate(_C):
            a1.plot(x, dlc[:, k], "o-", color=c, ms=3, lw=0.8, label=f"DLC half {k + 1}")
        a2.plot(x, _a(sr.imbalance), "s-", color="k", ms=3, lw=0.8, label="imbalance")
        for i, v in enumerate(x):
            a1.annotate(sr.motion[i], (v, np.nanmax(dlc[i])), fontsize=5.5, rotation=60, ha="left", va="bottom",
                        xytext=(1, 2), textcoords="offset points")
        failed = [v for v, _ in sr.failed]
        if failed:
            a2.plot(failed, np.zeros(len(failed)), "rx", label="model not built")
        for a in (a1, a2):
            a.axvline(n0, color="0.5", lw=0.6, ls="--")
            a.grid(alpha=0.3)
            a.tick_params(labelsize=6)
            a.legend(fontsize=6, loc="lower right")
        a1.set_title(f"{sr.name} (motion label at each point)", fontsize=8)
        a2.set_xlabel("input speed (rpm); dashed: operating point", fontsize=7)
    axes[0, 0].set_ylabel("DLC (-)", fontsize=7)
    axes[1, 0].set_ylabel("imbalance (fraction)", fontsize=7)
    lo, hi = axes[0, 0].get_ylim()
    axes[0, 0].set_ylim(lo, hi + 0.25 * (hi - lo))  # room for the labels
    return fig
