"""Journal-bearing figures: the speed sweep of seed Fig. 8 (stiffness and damping along X
and Y against journal speed, at fixed eccentricities and at the design load)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from webgear.physics.fileio import atomic_output  # noqa: E402

_PANELS = (("Kxx_N_per_m", "stiffness $K_{xx}$ (horizontal)", 1e-6, "MN/m"),
           ("Kyy_N_per_m", "stiffness $K_{yy}$ (vertical)", 1e-6, "MN/m"),
           ("Cxx_Ns_per_m", "damping $C_{xx}$ (horizontal)", 1e-3, "kN s/m"),
           ("Cyy_Ns_per_m", "damping $C_{yy}$ (vertical)", 1e-3, "kN s/m"))


def speed_sweep_figure(rows: list[dict], path: str | Path, title: str = "") -> Path:
    """Write the 2 x 2 sweep figure of ``webgear.physics.bearing.sweep.speed_sweep`` rows to ``path`` (PNG)."""
    path = Path(path)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), sharex=True)
    sweeps = list(dict.fromkeys(r["sweep"] for r in rows))
    for ax, (key, label, scale, unit) in zip(axes.ravel(), _PANELS):
        for s in sweeps:
            pts = [r for r in rows if r["sweep"] == s]
            equilibrium = s.startswith("W=")
            ax.plot([r["speed_rpm"] for r in pts], [r[key] * scale for r in pts],
                    "k-o" if equilibrium else "-", ms=3, lw=2 if equilibrium else 1.5,
                    label=(f"fixed load {s[2:]}" if equilibrium else f"fixed {s.replace('e=', 'e = ')}"))
        ax.set_title(label, fontsize=10)
        ax.set_ylabel(unit)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("journal speed (rpm)")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title or "journal bearing: stiffness and damping against speed (global frame)", fontsize=11)
    fig.tight_layout()
    with atomic_output(path, overwrite=True, field="--plot", suffix=".png") as tmp:
        fig.savefig(tmp, dpi=120)
    plt.close(fig)
    return path
