"""The recommended design beside the baseline, from the full model: derived ring quantities
(``webgear.physics.summary.ring_summary``), the DLC time histories and mesh-force spectra
(``webgear.physics.evaluate.evaluate`` with ``SolverSettings(record_series=True)``, Reynolds bearings, the
model's defaults), and a short speed sweep around the operating point with the motion labels
(``webgear.physics.dynamics.sweep.sweep``).

Cost: one batch of two runs and two sweeps of ``SPEED_POINTS`` runs: the located design's combined
forcing period is 850 mesh cycles, so each run integrates long windows (about a minute on two
busy cores; ``campaign_report(full_model=False)`` leaves this part out).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

SPEED_POINTS = 5
SPEED_SPAN = 0.15
"""The sweep: SPEED_POINTS speeds over the operating speed * (1 -+ SPEED_SPAN)."""

_C = ("tab:blue", "tab:red")

RING_ROWS = (("torsional stiffness", "torsional_stiffness_Nm_per_rad", 1.0, "N m/rad"),
             ("axial stiffness", "axial_stiffness_N_per_m", 1.0, "N/m"),
             ("lateral stiffness", "lateral_stiffness_N_per_m", 1.0, "N/m"),
             ("static wind-up", "static_windup_deg", 1.0, "deg"),
             ("spline clearance", "spline_clearance_deg", 1.0, "deg"),
             ("max shear stress", "max_shear_stress_Pa", 1e-6, "MPa"),
             ("allowable shear stress", "allowable_shear_stress_Pa", 1e-6, "MPa"),
             ("shear stress margin (allowable / max - 1)", "shear_stress_margin", 1.0, "-"),
             ("ring mass", "mass_kg", 1.0, "kg"),
             ("ring torque", "torque_Nm", 1.0, "N m"))


def ring_table(designs: dict[str, Any]) -> list[list[Any]]:
    """Rows (quantity, unit, value per design) of the derived ring quantities."""
    from webgear.physics.summary import ring_summary
    summ = {k: ring_summary(d) for k, d in designs.items()}
    rows: list[list[Any]] = [["ring material", "-", *[s["material"] for s in summ.values()]],
                             ["load path", "-", *[s["load_path"] for s in summ.values()]]]
    for label, key, scale, unit in RING_ROWS:
        rows.append([label, unit, *[(s[key] * scale if s.get(key) is not None else None) for s in summ.values()]])
    return rows


def full_runs(designs: dict[str, Any]) -> Any:
    """One batch Response of the designs with recorded series (default model, Reynolds bearings)."""
    from webgear.physics.dynamics.settings import SolverSettings
    from webgear.physics.evaluate import evaluate
    return evaluate(list(designs.values()), settings=SolverSettings(record_series=True, lyapunov=False))


def histories(r: Any, names: list[str], periods: float = 30.0) -> Figure:
    """DLC time histories F_i(t) / F_static of both halves, one column per design."""
    fig = Figure(figsize=(6.5, 2.6), constrained_layout=True)
    axes = np.atleast_1d(fig.subplots(1, len(names), sharey=True))
    for i, (ax, name) in enumerate(zip(axes, names)):
        t, s = r.item_series(i)
        Fs = r.static_mesh_force_N[i]
        n = min(len(t), int(periods * len(t) / max(r.window_periods[i], 1)))
        for k, c in enumerate(_C):
            ax.plot((t[:n] - t[0]) * 1e3, s[f"mesh_force_{k + 1}_N"][:n] / Fs, color=c, lw=0.6,
                    label=f"half {k + 1}: DLC {r.dlc[i, k]:.3f}")
        ax.set_title(f"{name} ({r.motion[i]})", fontsize=8)
        ax.set_xlabel("time in the window (ms)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper right")
    axes[0].set_ylabel("mesh force / static force (-)", fontsize=7)
    return fig


def spectra(r: Any, names: list[str]) -> Figure:
    """Mesh-force amplitude spectra of both halves, one column per design."""
    fig = Figure(figsize=(6.5, 2.5), constrained_layout=True)
    axes = np.atleast_1d(fig.subplots(1, len(names), sharey=True))
    for i, (ax, name) in enumerate(zip(axes, names)):
        f, amp = r.item_spectrum(i)
        for k, c in enumerate(_C):
            ax.semilogy(f / 1e3, amp[k] + 1e-6, color=c, lw=0.6, label=f"half {k + 1}")
        ax.set_title(name, fontsize=8)
        ax.set_xlabel("frequency (kHz)", fontsize=7)
        ax.set_xlim(0, min(60.0, f[-1] / 1e3))
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    axes[0].set_ylabel("mesh force amplitude (N)", fontsize=7)
    return fig


def speed_sweeps(designs: dict[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    """Speeds (rpm) and a SweepResult per design around the first design's operating speed."""
    from webgear.physics.dynamics.settings import SolverSettings
    from webgear.physics.dynamics.sweep import sweep
    n0 = next(iter(designs.values())).operating.speed_rpm
    speeds = np.linspace(n0 * (1 - SPEED_SPAN), n0 * (1 + SPEED_SPAN), SPEED_POINTS)
    # without the Lyapunov estimate (100 forcing periods more per run): the labels then come from
    # the Poincare section and its spectrum alone (webgear.physics.dynamics.classify)
    out = {k: sweep(d, "speed_rpm", [float(v) for v in speeds], settings=SolverSettings(lyapunov=False),
                    shared_mesh=True) for k, d in designs.items()}
    return speeds, out


def sweep_figure(speeds: np.ndarray, sweeps: dict[str, Any], n0: float) -> Figure:
    """DLC of both halves and imbalance against speed, the motion label at each point, one column
    per design (shared axes)."""
    fig = Figure(figsize=(6.5, 4.4), constrained_layout=True)
    axes = fig.subplots(2, len(sweeps), sharex=True, sharey="row", squeeze=False)
    for j, (name, sr) in enumerate(sweeps.items()):
        r, x = sr.response, np.asarray(sr.values, float)
        a1, a2 = axes[0, j], axes[1, j]
        for k, c in enumerate(_C):
            a1.plot(x, r.dlc[:, k], "o-", color=c, ms=3, lw=0.8, label=f"DLC half {k + 1}")
        a2.plot(x, r.imbalance, "s-", color="k", ms=3, lw=0.8, label="imbalance")
        for i, v in enumerate(x):
            a1.annotate(str(r.motion[i]), (v, r.dlc[i].max()), fontsize=5.5, rotation=60, ha="left", va="bottom",
                        xytext=(1, 2), textcoords="offset points")
        for a in (a1, a2):
            a.axvline(n0, color="0.5", lw=0.6, ls="--")
            a.grid(alpha=0.3)
            a.tick_params(labelsize=6)
            a.legend(fontsize=6, loc="lower right")
        a1.set_title(f"{name} (motion label at each point)", fontsize=8)
        a2.set_xlabel("input speed (rpm); dashed: operating point", fontsize=7)
        failed = [v for v, _ in sr.failed]
        if failed:
            a2.plot(failed, np.zeros(len(failed)), "rx", label="model not built")
    axes[0, 0].set_ylabel("DLC (-)", fontsize=7)
    axes[1, 0].set_ylabel("imbalance (fraction)", fontsize=7)
    lo, hi = axes[0, 0].get_ylim()
    axes[0, 0].set_ylim(lo, hi + 0.25 * (hi - lo))  # room for the labels
    return fig
