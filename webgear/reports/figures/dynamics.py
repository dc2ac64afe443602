"""Figures of the full dynamic model (seed Fig. 10-20 kinds), drawn from computed results.

* ``plot_simulation``: mesh forces as DLC F_i(t) / F_static of both halves, the relative
  acceleration and the mesh-force spectrum of one run;
* ``plot_materials``: Fig. 10, DLC histories of both halves for each ring material;
* ``plot_sweep``: for a numeric parameter, DLC and LSC of both halves (Fig. 15-20 kind), the RMS
  relative acceleration along both mesh lines (Fig. 11, 13) and the global bifurcation diagram:
  every Poincare-section sample of delta_1 (once per mesh period, the section the motion labels
  are defined on: a periodic point shows its n section points per period), coloured by its motion
  label, with the label's k (period in forcing periods) above the periodic points (Fig. 12, 14); for the ring material, ``plot_materials``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from webgear.physics.errors import InputError, Problem
from webgear.physics.fileio import atomic_output, output_problem

_C = ("tab:blue", "tab:red")


def save_png(fig: Figure, path: str | Path, overwrite: bool) -> Path:
    """Write ``fig`` to the PNG ``path`` atomically (refused if it exists, unless ``overwrite``)."""
    path = Path(path)
    problem = output_problem(path, force=overwrite)   # a missing parent folder is made when writing
    if problem:
        raise InputError(Problem("--plot", str(path), problem))
    with atomic_output(path, overwrite, field="--plot", suffix=".png") as tmp:
        fig.savefig(tmp, dpi=130)
    return path


def _dlc_axes(ax, r, i: int, periods: float = 30.0, label: str = "") -> None:
    t, s = r.item_series(i)
    Fs = r.static_mesh_force_N[i]
    n = min(len(t), int(periods * len(t) / max(r.window_periods[i], 1)))
    for k, c in enumerate(_C):
        ax.plot(t[:n] * 1e3, s[f"mesh_force_{k + 1}_N"][:n] / Fs, color=c, lw=0.8,
                label=f"p{k + 1}g{k + 1}: DLC {r.dlc[i, k]:.4f}")
    ax.set_title(label or r.labels[i] if r.labels else label, fontsize=9)
    ax.set_ylabel("F_i / F_static")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper right")


def plot_simulation(r, path: str | Path, title: str = "", overwrite: bool = False) -> Path:
    """One run: DLC histories, relative accelerations and the mesh-force spectrum."""
    if r.series is None:
        raise InputError(Problem("record_series", False, "must be on to plot a simulation"))
    fig = Figure(figsize=(9.0, 8.0), constrained_layout=True)
    a1, a2, a3 = fig.subplots(3, 1)
    _dlc_axes(a1, r, 0, label=f"{title}  ({r.status[0]}, {r.motion[0]})")
    t, s = r.item_series(0)
    f, amp = r.item_spectrum(0)
    n = min(len(t), 30 * len(t) // max(r.window_periods[0], 1))
    for k, c in enumerate(_C):
        a2.plot(t[:n] * 1e3, s[f"acceleration_{k + 1}_m_per_s2"][:n], color=c, lw=0.7,
                label=f"mesh line {k + 1}: RMS {r.rms_acceleration_m_per_s2[0, k]:.0f} m/s^2")
        a3.semilogy(f / 1e3, amp[k] + 1e-6, color=c, lw=0.8, label=f"half {k + 1}")
    a1.set_xlabel("time [ms]")
    a2.set_xlabel("time [ms]")
    a2.set_ylabel("relative acceleration [m/s^2]")
    a2.grid(alpha=0.3)
    a2.legend(fontsize=7)
    a3.set_xlabel("frequency [kHz]")
    a3.set_ylabel("mesh force amplitude [N]")
    a3.set_xlim(0, min(60.0, f[-1] / 1e3))
    a3.grid(alpha=0.3)
    a3.legend(fontsize=7)
    return save_png(fig, path, overwrite)


def plot_materials(sr, path: str | Path, overwrite: bool = False) -> Path:
    """Fig. 10: DLC histories of both halves, one panel per ring material."""
    r = sr.response
    if r.series is None:
        raise InputError(Problem("record_series", False, "must be on for the material figure"))
    n = len(sr.values)
    fig = Figure(figsize=(9.0, 2.2 * n), constrained_layout=True)
    axes = np.atleast_1d(fig.subplots(n, 1, sharex=True))
    for i, (ax, v) in enumerate(zip(axes, sr.values)):
        _dlc_axes(ax, r, i, label=f"{v}: imbalance {r.imbalance[i]:.4f} (fraction), {r.motion[i]}")
    axes[-1].set_xlabel("time [ms]")
    return save_png(fig, path, overwrite)


def plot_sweep(sr, path: str | Path, overwrite: bool = False) -> Path:
    """DLC/LSC, RMS acceleration and the bifurcation diagram against a numeric parameter."""
    if any(isinstance(v, str) for v in sr.values):
        return plot_materials(sr, path, overwrite)
    r = sr.response
    x = np.asarray(sr.values, float)
    fig = Figure(figsize=(9.0, 10.0), constrained_layout=True)
    a1, a2, a3, a4 = fig.subplots(4, 1, sharex=True)
    for k, c in enumerate(_C):
        a1.plot(x, r.dlc[:, k], ".-", color=c, ms=3, lw=0.8, label=f"DLC p{k + 1}g{k + 1}")
        a2.plot(x, r.lsc[:, k], ".-", color=c, ms=3, lw=0.8, label=f"LSC p{k + 1}g{k + 1}")
        a3.plot(x, r.rms_acceleration_m_per_s2[:, k], ".", color=c, ms=3, label=f"mesh line {k + 1}")
    _bifurcation(a4, x, r)
    a1.set_ylabel("DLC")
    a2.set_ylabel("LSC")
    a3.set_ylabel("RMS rel. acceleration [m/s^2]")
    a4.set_ylabel("section delta_1 - mean [um]")
    a4.set_xlabel(sr.key)
    if x.size > 1 and np.all(x > 0) and x.max() / x.min() > 20:  # a log sweep (power, web mass)
        a4.set_xscale("log")
    for ax in (a1, a2, a3):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    a4.grid(alpha=0.3)
    a1.set_title(f"sweep of {sr.key} ({len(x)} runs)", fontsize=9)
    return save_png(fig, path, overwrite)


_MOTION_COLOURS = {"period-1": "k", "period": "tab:green", "quasi-periodic": "tab:blue", "chaotic": "tab:orange",
                   "not settled": "tab:gray", "diverged": "tab:red"}


def _bifurcation(ax, x: np.ndarray, r) -> None:
    """Every section sample of delta_1 about the point's mean (the static deflection falls with
    speed), coloured by the motion label; k (the period in forcing periods) above each periodic
    point."""
    seen = set()
    top = max((np.nanmax(np.abs(r.poincare[i, :, 0] - np.nanmean(r.poincare[i, :, 0])))
               for i in range(len(x)) if np.isfinite(r.poincare[i, :, 0]).any()), default=0.0) * 1e6
    for i in range(len(x)):
        p = r.poincare[i, :, 0]
        p = p[np.isfinite(p)]
        kind = r.motion[i] if r.motion[i] == "period-1" or not r.motion[i].startswith("period-") else "period"
        colour = _MOTION_COLOURS.get(kind, "tab:gray")
        if p.size:
            ax.plot(np.full(p.size, x[i]), (p - p.mean()) * 1e6, ".", color=colour, ms=1.5, alpha=0.6,
                    label=None if kind in seen else ("period-k (k > 1)" if kind == "period" else kind))
            seen.add(kind)
        if kind.startswith("period"):
            ax.annotate(r.motion[i].split("-")[1], (x[i], 1.05 * top), fontsize=6, ha="center", color=colour)
    if seen:
        ax.legend(fontsize=7, loc="lower right", title="motion (k above: period in forcing periods)",
                  title_fontsize=7)
